// Child processes from an argument vector: arguments arrive byte for byte (no shell), exit codes,
// signals, programs that cannot be started, the environment, LEASH_PYTHON.
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "leash/experiments/process.h"

namespace leash::experiments {
namespace {

ProcessOptions capture() {
  ProcessOptions o;
  o.capture_stdout = true;
  return o;
}

TEST(Process, ArgumentsReachTheChildUnchanged) {
  const std::vector<std::string> hostile{"bob's results", "x';touch INJECTED;'", "$(touch INJECTED)", "`id`",
                                         "a;b c", "naïve café 結果", "-n", "\"quoted\" \\ back", ""};
  std::vector<std::string> argv{"/usr/bin/printf", "[%s]\\n"};
  argv.insert(argv.end(), hostile.begin(), hostile.end());
  const ProcessResult r = runProcess(argv, capture());
  ASSERT_TRUE(r.ok()) << r.describe();
  std::string expected;
  for (const auto& h : hostile) expected += "[" + h + "]\n";
  EXPECT_EQ(r.output, expected);
}

TEST(Process, ExitCodesSignalsAndProgramsThatDoNotStart) {
  ProcessResult r = runProcess({"/bin/sh", "-c", "exit 7"});
  EXPECT_TRUE(r.started);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.exit_code, 7);
  EXPECT_EQ(r.describe(), "exited with code 7");
  r = runProcess({"/bin/sh", "-c", "kill -KILL $$"});
  EXPECT_EQ(r.signal, 9);
  EXPECT_EQ(r.describe(), "was killed by signal 9 (Killed)");
  r = runProcess({"/no/such/program", "x"});
  EXPECT_FALSE(r.started);
  EXPECT_EQ(r.describe(), "could not be started: No such file or directory");
  EXPECT_TRUE(runProcess({"true"}).ok());  // looked up in PATH
  EXPECT_THROW(runProcess({}), std::invalid_argument);
}

TEST(Process, EnvironmentStderrAndOutputLimit) {
  ProcessOptions o = capture();
  o.env = {"LEASH_TEST_VALUE=a b;c", "HOME=/elsewhere"};
  ProcessResult r = runProcess({"/bin/sh", "-c", "printf '%s|%s' \"$LEASH_TEST_VALUE\" \"$HOME\""}, o);
  EXPECT_EQ(r.output, "a b;c|/elsewhere");
  o = capture();
  o.merge_stderr = true;
  r = runProcess({"/bin/sh", "-c", "echo out; echo err >&2"}, o);
  EXPECT_EQ(r.output, "out\nerr\n");
  o = capture();
  o.max_output_bytes = 10;
  r = runProcess({"/usr/bin/seq", "100000"}, o);
  EXPECT_TRUE(r.ok()) << r.describe();  // the rest is read and dropped: the child never blocks
  EXPECT_EQ(r.output, "1\n2\n3\n4\n5\n");
  EXPECT_GT(r.max_rss_kb, 0);
}

TEST(Process, PythonInterpreterHonoursLeashPython) {
  const char* old = std::getenv("LEASH_PYTHON");
  const std::string saved = old ? old : "";
  ::unsetenv("LEASH_PYTHON");
  EXPECT_EQ(pythonInterpreter(), "/usr/bin/python3");
  ::setenv("LEASH_PYTHON", "", 1);
  EXPECT_EQ(pythonInterpreter(), "/usr/bin/python3");
  ::setenv("LEASH_PYTHON", "/opt/py/bin/python3", 1);
  EXPECT_EQ(pythonInterpreter(), "/opt/py/bin/python3");
  if (old) ::setenv("LEASH_PYTHON", saved.c_str(), 1);
  else ::unsetenv("LEASH_PYTHON");
}

}  // namespace
}  // namespace leash::experiments
