#!/usr/bin/env python3
"""The open-loop tracking run on the real ROS1 laser bag (experiments/specs/tracking_ros1_bag.yaml) on its
first 20 s: the bag is imported per run (source.type ros1_bag), people come from the planar scan, the paper's
tracker locks the first moving person and tracks.csv holds what it followed; the report draws the tracks.
Skips when the shared datasets folder is absent (a fresh clone); runs in CI, where it is present.

Usage: test_tracking_ros1_bag.py LEASH_EXE SOURCE_DIR SHARED_DIR
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

LEASH, SRC, SHARED = sys.argv[1], sys.argv[2], sys.argv[3]
SPEC = os.path.join(SRC, "experiments", "specs", "tracking_ros1_bag.yaml")
BAG = os.path.join(SHARED, "datasets", "ros1_laser_people", "demo_stationary_simple_environment.bag")
MAX_RANGE_M = 5.6  # the scanner's range_max
SLICE_S = 20.0


class TrackingRos1Bag(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if not os.path.isfile(BAG):
            raise unittest.SkipTest(f"{BAG} absent (fresh clone): the real laser bag is not tested")
        cls.tmp = tempfile.TemporaryDirectory(prefix="leash-ros1-bag-")
        cls.out = os.path.join(cls.tmp.name, "out")
        # The runs' temporary episode folders go here (TMPDIR), so that the test can see them removed.
        cls.scratch = os.path.join(cls.tmp.name, "scratch")
        os.makedirs(cls.scratch)
        cls.proc = subprocess.run([LEASH, "run", SPEC, "--out", cls.out, "--no-progress", "--set", "source.path=" + BAG,
                                  "--set", f"source.ros1.duration_s={SLICE_S}"], capture_output=True, text=True,
                                  env=dict(os.environ, TMPDIR=cls.scratch))
        cls.run_dir = os.path.join(cls.out, "runs", "laser_people", "paper", "1")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def tracks(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stdout + self.proc.stderr)
        t = np.genfromtxt(os.path.join(self.run_dir, "tracks.csv"), delimiter=",", names=True)
        self.assertEqual(t.dtype.names, ("t_s", "track_id", "x_m", "y_m", "vx_mps", "vy_mps"))
        return np.atleast_1d(t)

    def test_a_person_walks_through_the_scan_and_is_tracked(self):
        t = self.tracks()
        longest = max(np.unique(t["track_id"]), key=lambda k: np.count_nonzero(t["track_id"] == k))
        m = t["track_id"] == longest
        x, y, time = t["x_m"][m], t["y_m"][m], t["t_s"][m]
        self.assertGreaterEqual(time[-1] - time[0], 10.0)  # held for most of the slice
        np.testing.assert_allclose(np.diff(time), 0.1, atol=1e-3)  # every 10 Hz update of the run
        path = np.sum(np.hypot(np.diff(x), np.diff(y)))
        self.assertGreater(path, 5.0)  # a walk, not a static object's jitter
        self.assertGreater(max(np.ptp(x), np.ptp(y)), 2.0)  # across the room
        # Walking speeds, both from the positions and from the filter's velocity.
        self.assertLess(np.percentile(np.hypot(np.diff(x), np.diff(y)) / 0.1, 95), 2.5)
        self.assertLess(np.percentile(np.hypot(t["vx_mps"][m], t["vy_mps"][m]), 95), 2.5)

    def test_the_imported_episode_is_removed_after_the_run(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        self.assertEqual(os.listdir(self.scratch), [])

    def test_tracks_stay_in_the_scanners_field_of_view(self):
        t = self.tracks()
        r = np.hypot(t["x_m"], t["y_m"])
        self.assertLess(r.max(), MAX_RANGE_M)
        self.assertGreater(t["x_m"].min(), 0.0)  # the 180 deg scan looks along +x
        self.assertLessEqual(t["t_s"].max(), SLICE_S + 0.1)

    def test_metrics_are_the_tracks_and_the_runtimes(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        with open(os.path.join(self.out, "summary.json")) as handle:
            summary = json.load(handle)
        (case,) = summary["cases"]
        m = case["metrics"]
        self.assertGreaterEqual(m["track_count"]["mean"], 1)
        self.assertGreater(m["locked_time_rate"]["mean"], 0.5)
        self.assertGreaterEqual(m["track_length_max_s"]["mean"], 10.0)
        self.assertIn("runtime_tracker_p95_ms", m)
        self.assertNotIn("leader_id_accuracy", m)  # nothing says who the leader is
        for name in ("track_count", "track_length_mean_s", "track_length_max_s", "track_path_max_m",
                     "locked_time_rate"):
            self.assertIn(name, summary["metrics_info"])
        self.assertIn("open loop on a recording: the pipeline's commands were not applied",
                      [w["message"] for w in case["warnings"]])
        with open(os.path.join(self.run_dir, "scan_points.csv")) as handle:
            self.assertEqual(handle.readline(), "t_s,x_m,y_m\n")
            self.assertGreater(sum(1 for _ in handle), 1000)

    def test_the_report_draws_the_tracks(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        r = subprocess.run([LEASH, "report", self.out], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        with open(os.path.join(self.out, "report", "tracks_laser_people_paper.png"), "rb") as handle:
            self.assertEqual(handle.read(8), b"\x89PNG\r\n\x1a\n")

    def test_a_missing_bag_is_bad_input(self):
        missing = os.path.join(self.tmp.name, "missing.bag")
        r = subprocess.run([LEASH, "run", SPEC, "--out", os.path.join(self.tmp.name, "bad"), "--no-progress",
                            "--set", "source.path=" + missing], capture_output=True, text=True)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertEqual(r.stderr.strip(), f"leash: {missing}: cannot read ROS1 bag: cannot open file "
                                           "(case laser_people, variant paper)")
        self.assertFalse(os.path.exists(os.path.join(self.tmp.name, "bad")))
        r = subprocess.run([LEASH, "validate", SPEC, "--set", "source.path=''"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertEqual(r.stderr.strip(), "leash: --set source.path: required when type is ros1_bag (a ROS1 bag) "
                                           "(case laser_people, variant paper)")


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
