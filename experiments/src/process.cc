#include "leash/experiments/process.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace leash::experiments {
namespace {

/// This process's environment with `extra` (NAME=value) added, replacing entries of the same name.
std::vector<std::string> mergedEnvironment(const std::vector<std::string>& extra) {
  std::vector<std::string> out;
  auto nameOf = [](const std::string& entry) { return entry.substr(0, entry.find('=')); };
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    const std::string entry = *e;
    bool replaced = false;
    for (const auto& x : extra) replaced = replaced || nameOf(x) == nameOf(entry);
    if (!replaced) out.push_back(entry);
  }
  out.insert(out.end(), extra.begin(), extra.end());
  return out;
}

std::vector<char*> pointers(std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (auto& s : strings) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

}  // namespace

std::string ProcessResult::describe() const {
  if (!started) return "could not be started: " + error;
  if (signal != 0) return "was killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
  return "exited with code " + std::to_string(exit_code);
}

ProcessResult runProcess(const std::vector<std::string>& argv, const ProcessOptions& options) {
  if (argv.empty() || argv.front().empty()) throw std::invalid_argument("runProcess: no program given");
  std::vector<std::string> args = argv;
  std::vector<std::string> env = mergedEnvironment(options.env);
  std::vector<char*> arg_ptrs = pointers(args), env_ptrs = pointers(env);

  int pipe_fd[2] = {-1, -1};
  if (options.capture_stdout && ::pipe2(pipe_fd, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("runProcess: pipe failed: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (options.capture_stdout) posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], STDOUT_FILENO);
  if (options.capture_stdout && options.merge_stderr) posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], STDERR_FILENO);
  else if (options.discard_stderr) posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  if (!options.cwd.empty()) posix_spawn_file_actions_addchdir_np(&actions, options.cwd.c_str());

  ProcessResult result;
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, args.front().c_str(), &actions, nullptr, arg_ptrs.data(), env_ptrs.data());
  posix_spawn_file_actions_destroy(&actions);
  if (options.capture_stdout) ::close(pipe_fd[1]);
  if (rc != 0) {
    if (options.capture_stdout) ::close(pipe_fd[0]);
    result.error = std::strerror(rc);
    return result;
  }
  result.started = true;
  if (options.capture_stdout) {
    char buf[4096];
    while (true) {
      const ssize_t n = ::read(pipe_fd[0], buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      const std::size_t room = options.max_output_bytes - std::min(options.max_output_bytes, result.output.size());
      result.output.append(buf, std::min(room, static_cast<std::size_t>(n)));
    }
    ::close(pipe_fd[0]);
  }
  int status = 0;
  struct rusage usage {};
  while (::wait4(pid, &status, 0, &usage) < 0) {
    if (errno != EINTR) {
      result.error = std::string("wait failed: ") + std::strerror(errno);
      return result;
    }
  }
  result.max_rss_kb = usage.ru_maxrss;
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  return result;
}

std::string pythonInterpreter() {
  const char* env = std::getenv("LEASH_PYTHON");
  return env != nullptr && *env != '\0' ? env : "/usr/bin/python3";
}

}  // namespace leash::experiments
