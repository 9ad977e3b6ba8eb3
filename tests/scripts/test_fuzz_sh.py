#!/usr/bin/python3
"""scripts/fuzz.sh on fake fuzz targets (shell scripts that answer like libFuzzer: a final
`stat::number_of_executed_units` line, an exit status, an input saved under -artifact_prefix): a target
passes only if it exited 0, printed its final stats and saved no input, and the script's exit status
and its per-target lines say which one failed. The verdict comes from each target's own exit status,
kept in a file: `wait PID` lost it when the PID was reused during 10-minute runs, and a clean run
exited 1.

Usage: test_fuzz_sh.py (paths are relative to this file)
"""
import os
import stat
import subprocess
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
FUZZ_SH = os.path.join(ROOT, "scripts", "fuzz.sh")

# Each fake target: the shell body run after `prefix` is set from -artifact_prefix=...; a run on one
# input file (how fuzz.sh reproduces a finding) prints the body's reproduction line.
FAKES = {
    "fuzz_fake_clean": 'echo "stat::number_of_executed_units: 1234"; exit 0',
    "fuzz_fake_crash": 'echo "ERROR: fake crash" > "${prefix}crash-0123"; '
                       'echo "stat::number_of_executed_units: 77"; exit 1',
    "fuzz_fake_status": 'echo "stat::number_of_executed_units: 5"; exit 70',
    "fuzz_fake_killed": 'echo "#1 INITED"; exit 0',
    "fuzz_fake_slow": 'echo slow > "${prefix}slow-unit-99"; echo "stat::number_of_executed_units: 9"; exit 0',
}
SCRIPT = """#!/bin/sh
prefix=
for a in "$@"; do
  case $a in -artifact_prefix=*) prefix=${a#-artifact_prefix=} ;; esac
done
if [ $# -eq 1 ]; then echo "ERROR: reproduced $1"; exit 1; fi
%s
"""


class FuzzScript(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.build = self.tmp.name
        os.mkdir(os.path.join(self.build, "fuzz"))
        for name, body in FAKES.items():
            path = os.path.join(self.build, "fuzz", name)
            with open(path, "w") as f:
                f.write(SCRIPT % body)
            os.chmod(path, os.stat(path).st_mode | stat.S_IXUSR)

    def tearDown(self):
        self.tmp.cleanup()

    def fuzz(self, targets):
        env = dict(os.environ, LEASH_FUZZ_JOBS="2", LEASH_FUZZ_TARGETS=targets)
        r = subprocess.run(["/bin/bash", FUZZ_SH, "1", self.build], capture_output=True, text=True, env=env,
                           cwd=ROOT, timeout=60)
        return r.returncode, r.stdout, r.stderr

    def run_dir(self, name):
        return os.path.join(self.build, "fuzz", "run", name)

    def test_clean_targets_pass(self):
        code, out, err = self.fuzz("clean|slow")
        self.assertEqual(code, 0, out + err)
        self.assertIn("fuzz.sh: fuzz_fake_clean: 1234 executions in 1 s, no finding\n", out)
        self.assertIn("fuzz.sh: fuzz_fake_slow: 9 executions in 1 s, no finding\n", out)  # slow units are no finding
        self.assertTrue(out.endswith("fuzz.sh: 2 targets, no finding\n"), out)
        self.assertEqual(err, "")

    def test_a_saved_input_is_a_finding(self):
        code, out, err = self.fuzz("clean|crash")
        self.assertEqual(code, 1)
        log = os.path.join(self.run_dir("fuzz_fake_crash"), "log.txt")
        saved = os.path.join(self.run_dir("fuzz_fake_crash"), "findings", "crash-0123")
        self.assertIn("fuzz.sh: fuzz_fake_crash: FINDING after 77 executions (exit status 1); log %s\n" % log, out)
        self.assertIn("fuzz.sh: fuzz_fake_crash: input saved as %s; reproduce: %s/fuzz/fuzz_fake_crash %s\n"
                      % (saved, self.build, saved), out)
        self.assertIn("    ERROR: reproduced %s\n" % saved, out)
        self.assertIn("fuzz.sh: fuzz_fake_clean: 1234 executions in 1 s, no finding\n", out)
        self.assertEqual(err, "fuzz.sh: findings (see above)\n")

    def test_a_failing_exit_status_is_a_finding_of_that_target(self):
        code, out, err = self.fuzz("clean|status")
        self.assertEqual(code, 1)
        log = os.path.join(self.run_dir("fuzz_fake_status"), "log.txt")
        self.assertIn("fuzz.sh: fuzz_fake_status: FINDING after 5 executions (exit status 70); log %s\n" % log, out)
        self.assertIn("fuzz.sh: fuzz_fake_clean: 1234 executions in 1 s, no finding\n", out)
        self.assertEqual(err, "fuzz.sh: findings (see above)\n")

    def test_a_run_without_final_stats_is_a_finding(self):
        code, out, err = self.fuzz("killed")
        self.assertEqual(code, 1)
        log = os.path.join(self.run_dir("fuzz_fake_killed"), "log.txt")
        self.assertIn("fuzz.sh: fuzz_fake_killed: FINDING after ? executions (exit status 0); log %s\n" % log, out)
        self.assertEqual(err, "fuzz.sh: findings (see above)\n")

    def test_no_matching_target_is_an_error(self):
        code, out, err = self.fuzz("nosuchtarget")
        self.assertEqual(code, 1)
        self.assertEqual(err, "fuzz.sh: no fuzz targets matching 'nosuchtarget' in %s/fuzz (configure with "
                              "-DLEASH_FUZZ=ON and build)\n" % self.build)


if __name__ == "__main__":
    unittest.main(verbosity=2)
