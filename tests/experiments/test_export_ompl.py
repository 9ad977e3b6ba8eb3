#!/usr/bin/env python3
"""`leash export --ompl DIR OUT.db`: a small planner comparison (two planners, two seeds) written as an OMPL
benchmark database: the tables and columns of ompl_benchmark_statistics, one value per planner equal to
the results folder's, progress rows from the trajectories, OMPL's own view queries on the file (when
ompl-demos is installed), and each refusal as one exact message with exit code 2.

Usage: test_export_ompl.py LEASH_EXE SOURCE_DIR
"""
import json
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile
import unittest

LEASH, SRC = sys.argv[1], sys.argv[2]
FIXTURES = os.path.join(SRC, "tests", "experiments", "fixtures")
OMPL_STATISTICS = "/usr/bin/ompl_benchmark_statistics"


def leash(*args):
    r = subprocess.run([LEASH, *args], capture_output=True, text=True, timeout=120)
    return r.returncode, r.stdout + r.stderr


def columns(db, table):
    return [(c[1], c[2]) for c in db.execute("PRAGMA table_info(%s)" % table)]


class ExportOmpl(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="leash_export_")
        cls.results = os.path.join(cls.tmp, "planners")
        code, out = leash("run", os.path.join(FIXTURES, "tiny_planners.yaml"), "--out", cls.results, "--jobs", "1",
                          "--no-progress")
        assert code == 0, out
        cls.db_path = os.path.join(cls.tmp, "planners.db")
        code, out = leash("export", "--ompl", cls.results, cls.db_path)
        assert code == 0, out
        cls.out = out
        with open(os.path.join(cls.results, "summary.json")) as f:
            cls.summary = json.load(f)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def setUp(self):
        self.db = sqlite3.connect(self.db_path)

    def tearDown(self):
        self.db.close()

    def test_message(self):
        self.assertEqual(self.out, "leash: wrote %s: 1 experiments, 2 planner configurations, 4 runs, 80 progress "
                                   "rows\n" % self.db_path)

    def test_ompl_tables_and_columns(self):
        tables = {r[0] for r in self.db.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
        self.assertLessEqual({"experiments", "plannerConfigs", "enums", "runs", "progress"}, tables)
        self.assertEqual(columns(self.db, "experiments"), [
            ("id", "INTEGER"), ("name", "VARCHAR(512)"), ("totaltime", "REAL"), ("timelimit", "REAL"),
            ("memorylimit", "REAL"), ("runcount", "INTEGER"), ("version", "VARCHAR(128)"),
            ("hostname", "VARCHAR(1024)"), ("cpuinfo", "TEXT"), ("date", "DATETIME"), ("seed", "VARCHAR(24)"),
            ("setup", "TEXT")])
        self.assertEqual(columns(self.db, "plannerConfigs"), [("id", "INTEGER"), ("name", "VARCHAR(512)"),
                                                              ("settings", "TEXT")])
        self.assertEqual(columns(self.db, "enums"), [("name", "VARCHAR(512)"), ("value", "INTEGER"),
                                                     ("description", "TEXT")])
        runs = columns(self.db, "runs")
        self.assertEqual(runs[:7], [("id", "INTEGER"), ("experimentid", "INTEGER"), ("plannerid", "INTEGER"),
                                    ("seed", "INTEGER"), ("solved", "BOOLEAN"), ("status", "ENUM"), ("time", "REAL")])
        metrics = sorted({m for c in self.summary["cases"] for m in c["metrics"]})
        self.assertEqual(runs[7:], [(m, "REAL") for m in metrics])
        self.assertEqual(columns(self.db, "progress"), [("runid", "INTEGER"), ("time", "REAL"),
                                                        ("leader_distance_m", "REAL"), ("clearance_static_m", "REAL"),
                                                        ("clearance_people_m", "REAL")])
        self.assertEqual(list(self.db.execute("SELECT * FROM enums ORDER BY value")), [
            ("status", 0, "success"), ("status", 1, "collision"), ("status", 2, "missed the set point"),
            ("status", 3, "run failed")])

    def test_experiment_row(self):
        (name, runcount, timelimit, version, seed, setup), = self.db.execute(
            "SELECT name, runcount, timelimit, version, seed, setup FROM experiments")
        self.assertEqual((name, runcount, timelimit, seed), ("doorway", 2, 2.0, "1"))
        self.assertEqual(version, "leash " + self.summary["context"]["leash_version"])
        self.assertEqual(json.loads(setup)["params"], self.summary["cases"][0]["params"])

    def test_one_value_per_planner(self):
        rows = {name: (n, solved, path, time, settings) for name, n, solved, path, time, settings in self.db.execute(
            "SELECT plannerConfigs.name, COUNT(*), AVG(solved), AVG(path_length_m), AVG(time), settings FROM runs "
            "JOIN plannerConfigs ON plannerConfigs.id = runs.plannerid GROUP BY plannerConfigs.id")}
        self.assertEqual(sorted(rows), ["beacon_only", "rmp"])
        for case in self.summary["cases"]:
            n, solved, path, time, settings = rows[case["variant"]]
            m = case["metrics"]
            self.assertEqual(n, 2)
            self.assertAlmostEqual(solved, m["success"]["mean"], places=12)
            self.assertAlmostEqual(path, m["path_length_m"]["mean"], places=12)
            self.assertAlmostEqual(time, m["runtime_planner_p50_ms"]["mean"] / 1000, places=12)
            self.assertEqual(json.loads(settings)["planner"]["type"], case["variant"])
        for variant, seed, path in self.db.execute(
                "SELECT plannerConfigs.name, seed, path_length_m FROM runs JOIN plannerConfigs "
                "ON plannerConfigs.id = runs.plannerid"):
            case = next(c for c in self.summary["cases"] if c["variant"] == variant)
            self.assertEqual(path, case["metrics"]["path_length_m"]["values"][case["seed_values"].index(seed)])

    def test_progress_from_trajectories(self):
        with open(os.path.join(self.results, "runs", "doorway", "rmp", "2", "trajectories.csv")) as f:
            last = f.read().strip().split("\n")[-1].split(",")
        (t, distance), = self.db.execute(
            "SELECT progress.time, leader_distance_m FROM progress JOIN runs ON runs.id = progress.runid JOIN plannerConfigs "
            "ON plannerConfigs.id = runs.plannerid WHERE plannerConfigs.name = 'rmp' AND runs.seed = 2 "
            "ORDER BY progress.time DESC LIMIT 1")
        self.assertEqual(t, float(last[0]))
        self.assertAlmostEqual(distance, ((float(last[4]) - float(last[1])) ** 2 +
                                          (float(last[5]) - float(last[2])) ** 2) ** 0.5, places=9)

    def test_ompl_views(self):
        if not os.path.exists(OMPL_STATISTICS):
            self.skipTest("ompl-demos is not installed (scripts/install_deps.sh installs it)")
        copy = os.path.join(self.tmp, "views.db")
        shutil.copy(self.db_path, copy)
        r = subprocess.run([OMPL_STATISTICS, "-d", copy, "-v"], capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 0, r.stderr)
        db = sqlite3.connect(copy)
        best = list(db.execute("SELECT plannerConfigs.name, avg_solved FROM bestPlannerConfigs JOIN plannerConfigs "
                               "ON plannerConfigs.id = bestPlannerConfigs.plannerid"))
        db.close()
        rates = {c["variant"]: c["metrics"]["success"]["mean"] for c in self.summary["cases"]}
        self.assertEqual(sorted(best), sorted(rates.items()))

    def test_refusals(self):
        aoa = os.path.join(self.tmp, "aoa")
        self.assertEqual(leash("run", os.path.join(FIXTURES, "tiny_aoa.yaml"), "--out", aoa, "--seeds", "1", "--set",
                               "protocol.duration_s=1", "--set", "protocol.bias_floor_step_deg=0", "--jobs", "1",
                               "--no-progress")[0], 0)
        out = os.path.join(self.tmp, "refused.db")
        self.assertEqual(leash("export", "--ompl", aoa, out),
                         (2, "leash: %s: kind aoa: --ompl exports a planner comparison, a results folder of kind "
                             "follow\n" % aoa))
        self.assertEqual(leash("export", "--ompl", os.path.join(self.tmp, "none"), out),
                         (2, "leash: %s: not a results folder (no such folder)\n" % os.path.join(self.tmp, "none")))
        self.assertEqual(leash("export", "--ompl", self.results, self.tmp),
                         (2, "leash: %s: is a folder; expected the path of the database file to write\n" % self.tmp))
        text = os.path.join(self.tmp, "notes.txt")
        with open(text, "w") as f:
            f.write("keep me\n")
        self.assertEqual(leash("export", "--ompl", self.results, text),
                         (2, "leash: %s: exists and is not an SQLite database; leash replaces only a database\n" % text))
        with open(text) as f:
            self.assertEqual(f.read(), "keep me\n")
        nowhere = os.path.join(self.tmp, "no", "such", "x.db")
        self.assertEqual(leash("export", "--ompl", self.results, nowhere),
                         (2, "leash: %s: cannot create the database: no folder %s\n" % (nowhere, os.path.dirname(nowhere))))
        self.assertFalse(os.path.exists(out))
        self.assertEqual(leash("export", self.results, out)[0], 2)

    def test_malformed_trajectory(self):
        broken = os.path.join(self.tmp, "broken")
        shutil.copytree(self.results, broken)
        csv = os.path.join(broken, "runs", "doorway", "beacon_only", "1", "trajectories.csv")
        with open(csv, "a") as f:
            f.write("1.0,abc,0,0,0,0,0,0\n")
        out = os.path.join(self.tmp, "broken.db")
        self.assertEqual(leash("export", "--ompl", broken, out),
                         (2, 'leash: %s:22: "abc": expected a number\n' % csv))
        self.assertFalse(os.path.exists(out))
        self.assertFalse(os.path.exists(out + ".tmp"))

    def test_replaces_an_old_database(self):
        again = os.path.join(self.tmp, "again.db")
        self.assertEqual(leash("export", "--ompl", self.results, again)[0], 0)
        self.assertEqual(leash("export", "--ompl", self.results, again)[0], 0)
        db = sqlite3.connect(again)
        self.assertEqual(db.execute("SELECT COUNT(*) FROM runs").fetchone()[0], 4)
        db.close()


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
