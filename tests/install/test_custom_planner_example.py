"""The harness as an installed CMake package, used from a user's own repository.

Installs the leash build to a temporary prefix (`cmake --install`), configures and builds the separate
project examples/custom_planner against it (find_package(leash), its planner in a static library,
leash_add_executable), runs the example's spec with that executable, and checks that the planner ran
with its parameters: the speed limit bounds the path, the faster limit follows closer. The shipped
`leash` of the same prefix does not know the planner (bad input, exit 2).

Usage: test_custom_planner_example.py BUILD_DIR SOURCE_DIR CXX_COMPILER LIBRARIES [COMPILER_LAUNCHER]
LIBRARIES: every leash library the build defines, NAME=HEADER_DIR joined by commas.
"""
import json
import os
import re
import shutil
import sqlite3
import subprocess
import sys
import tempfile
import unittest

BUILD, SRC, CXX = sys.argv[1:4]
LIBRARIES = dict(entry.split("=", 1) for entry in sys.argv[4].split(","))
LAUNCHER = sys.argv[5] if len(sys.argv) > 5 else ""
EXAMPLE = os.path.join(SRC, "examples", "custom_planner")
SPEC = os.path.join(EXAMPLE, "straight.yaml")
DURATION_S = 20.0  # scene.duration_s of straight.yaml


def run(argv, **kw):
    """The finished process of argument vector `argv` (no shell), its output captured as text."""
    return subprocess.run(argv, capture_output=True, text=True, **kw)


class InstalledPackage(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="leash_install_")
        cls.prefix = os.path.join(cls.tmp, "prefix")
        cls.build = os.path.join(cls.tmp, "build")
        r = run(["cmake", "--install", BUILD, "--prefix", cls.prefix])
        if r.returncode != 0:
            raise AssertionError("cmake --install failed:\n" + r.stdout + r.stderr)
        configure = ["cmake", "-S", EXAMPLE, "-B", cls.build, "-DCMAKE_BUILD_TYPE=Release",
                     "-DCMAKE_PREFIX_PATH=" + cls.prefix, "-DCMAKE_CXX_COMPILER=" + CXX,
                     "-DCMAKE_COMPILE_WARNING_AS_ERROR=ON", "-DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF"]
        if LAUNCHER:
            configure.append("-DCMAKE_CXX_COMPILER_LAUNCHER=" + LAUNCHER)
        env = dict(os.environ)
        env.pop("CMAKE_PREFIX_PATH", None)
        cls.configure = run(configure, env=env)
        cls.built = None
        if cls.configure.returncode == 0:
            cls.built = run(["cmake", "--build", cls.build, "--parallel", "2"], env=env)
        cls.exe = os.path.join(cls.build, "leash_custom")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def require_built(self):
        self.assertEqual(self.configure.returncode, 0, "configure failed:\n" + self.configure.stdout + self.configure.stderr)
        self.assertEqual(self.built.returncode, 0, "build failed:\n" + self.built.stdout + self.built.stderr)

    def test_package_layout(self):
        for rel in ["lib/cmake/leash/leashConfig.cmake", "lib/cmake/leash/leashConfigVersion.cmake",
                    "lib/cmake/leash/LeashExecutable.cmake", "bin/leash"]:
            self.assertTrue(os.path.exists(os.path.join(self.prefix, rel)), rel)

    def test_every_library_is_exported_with_its_headers(self):
        self.assertGreater(len(LIBRARIES), 10)
        with open(os.path.join(self.prefix, "lib/cmake/leash/leashTargets.cmake")) as f:
            targets = f.read()
        for name, header_dir in sorted(LIBRARIES.items()):
            self.assertIn("add_library(leash::%s STATIC IMPORTED)" % name, targets)
            self.assertTrue(os.path.exists(os.path.join(self.prefix, "lib", "libleash_%s.a" % name)), name)
            headers = [os.path.relpath(os.path.join(d, f), header_dir)
                       for d, _, files in os.walk(header_dir) for f in files if f.endswith(".h")]
            self.assertTrue(headers, header_dir)
            for rel in headers:
                self.assertTrue(rel.startswith("leash" + os.sep), rel)
                self.assertTrue(os.path.exists(os.path.join(self.prefix, "include", rel)), rel)

    def test_found_the_installed_package(self):
        self.require_built()
        with open(os.path.join(self.build, "CMakeCache.txt")) as f:
            cache = f.read()
        m = re.search(r"^leash_DIR:PATH=(.*)$", cache, re.M)
        self.assertIsNotNone(m)
        self.assertEqual(os.path.realpath(m.group(1)), os.path.realpath(os.path.join(self.prefix, "lib/cmake/leash")))

    def test_lists_the_planner(self):
        self.require_built()
        r = run([self.exe, "list"])
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertRegex(r.stdout, r"\n  straight_to_goal +example from examples/custom_planner: ")

    def test_spec_runs_with_the_planner(self):
        self.require_built()
        out = os.path.join(self.tmp, "out")
        r = run([self.exe, "run", SPEC, "--out", out, "--jobs", "1", "--no-progress"])
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
        cases = {c["variant"]: c for c in summary["cases"]}
        self.assertEqual(sorted(cases), ["limit_0_3", "limit_1_0"])
        db = sqlite3.connect(os.path.join(out, "results.sqlite"))
        try:
            runs = {v: json.loads(p) for v, p in db.execute("SELECT variant, params_json FROM runs")}
        finally:
            db.close()
        for variant, limit in [("limit_0_3", 0.3), ("limit_1_0", 1.0)]:
            self.assertEqual(cases[variant]["failed_runs"], 0)
            # The typed configuration the planner was built with: the example's Params, defaults filled in.
            self.assertEqual(runs[variant]["pipeline"]["planner"],
                             {"type": "straight_to_goal",
                              "straight_to_goal": {"max_speed_mps": limit, "gain_per_s": 1.0, "yaw_gain_per_s": 2.0,
                                                   "tolerance_m": 0.1, "turn_first_deg": 45.0}})
        slow = {k: v["mean"] for k, v in cases["limit_0_3"]["metrics"].items()}
        fast = {k: v["mean"] for k, v in cases["limit_1_0"]["metrics"].items()}
        # The speed limit bounds the path (0.3 m/s for 20 s); the robot moved.
        self.assertLessEqual(slow["path_length_m"], 0.3 * DURATION_S + 0.05)
        self.assertGreater(slow["path_length_m"], 0.8 * 0.3 * DURATION_S)
        # With 1 m/s it keeps up with the leader (0.9 m/s): a longer path, a smaller distance error.
        self.assertGreater(fast["path_length_m"], slow["path_length_m"] + 2.0)
        self.assertLess(fast["follow_distance_error_mean_m"], 0.5 * slow["follow_distance_error_mean_m"])
        self.assertEqual(fast["success"], 1.0)
        self.assertEqual(fast["collisions_static"] + fast["collisions_people"], 0.0)

    def test_shipped_leash_does_not_know_the_planner(self):
        with open(SPEC) as f:
            lines = f.read().splitlines()
        line = next(i + 1 for i, l in enumerate(lines) if l.strip() == "type: straight_to_goal")
        r = run([os.path.join(self.prefix, "bin", "leash"), "validate", SPEC])
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertTrue(r.stderr.startswith("leash: %s:%d: pipeline.planner.type: unknown planner 'straight_to_goal'"
                                            % (SPEC, line)), r.stderr)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
