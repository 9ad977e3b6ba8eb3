#pragma once
/// @file process.h
/// Starting child processes (the report and picture scripts, git) from an argument vector with
/// posix_spawn, never through a shell: every argument reaches the child byte for byte, whatever
/// quotes, spaces, `$(...)`, `;` or non-ASCII letters a path holds.

#include <cstddef>
#include <string>
#include <vector>

namespace leash::experiments {

/// How a child process ended.
struct ProcessResult {
  bool started = false;   ///< false: the program could not be started (`error` says why)
  int exit_code = -1;     ///< the exit status when the child exited normally, else -1
  int signal = 0;         ///< the signal that ended the child, else 0
  std::string error;      ///< why it could not be started (strerror text), empty otherwise
  std::string output;     ///< the child's stdout when ProcessOptions::capture_stdout
  long max_rss_kb = 0;    ///< peak resident memory of the child [KiB] (getrusage ru_maxrss)

  /// True if the child started and exited with code 0.
  bool ok() const { return started && signal == 0 && exit_code == 0; }
  /// In words: "exited with code 2", "was killed by signal 9 (Killed)", "could not be started: ...".
  std::string describe() const;
};

/// How to start a child process.
struct ProcessOptions {
  bool capture_stdout = false;              ///< collect stdout into ProcessResult::output (else inherited)
  bool discard_stderr = false;              ///< send stderr to /dev/null (else inherited)
  bool merge_stderr = false;                ///< with capture_stdout: stderr goes into the same capture
  std::vector<std::string> env;             ///< NAME=value entries added to, or replacing in, this process's environment
  std::string cwd;                          ///< working folder of the child; empty: this process's
  std::size_t max_output_bytes = 1 << 20;   ///< captured stdout beyond this many bytes is read and dropped
};

/// Runs `argv` and waits for it. argv[0] is the program: a path, or a name looked up in PATH when it
/// has no '/'. A program that cannot be started gives `started == false`, not an exception. Throws
/// std::invalid_argument for an empty `argv`, std::runtime_error if no pipe can be created.
ProcessResult runProcess(const std::vector<std::string>& argv, const ProcessOptions& options = {});

/// The Python interpreter that runs leash's scripts (reports/report.py, reports/scene_figure.py):
/// $LEASH_PYTHON if it is set and not empty, else /usr/bin/python3 (Debian's, with matplotlib).
std::string pythonInterpreter();

}  // namespace leash::experiments
