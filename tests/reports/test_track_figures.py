#!/usr/bin/python3
"""The track figure of `leash report` (reports/leash_report/track_figures.py) on a hand-made follow results
folder without ground truth: the top-down view of the logged scan returns and the tracks, one colour per
track, beside when each was held; none for a case with truth (no track_count), and no empty robot-path
figure where trajectories.csv holds only its header.

    /usr/bin/python3 tests/reports/test_track_figures.py
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
REPORT = os.path.join(SOURCE, "reports", "report.py")
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(SOURCE, "reports"))
import make_fixture  # noqa: E402

SCAN_POINTS = 300  # 3 logged scans of 100 returns


def write_run(run_dir, with_tracks):
    os.makedirs(run_dir)
    with open(os.path.join(run_dir, "trajectories.csv"), "w") as handle:
        handle.write("t_s,robot_x_m,robot_y_m,robot_yaw_rad,leader_x_m,leader_y_m,clearance_static_m,"
                     "clearance_people_m\n")  # a recording: no truth, no rows
    with open(os.path.join(run_dir, "tracks.csv"), "w") as handle:
        handle.write("t_s,track_id,x_m,y_m,vx_mps,vy_mps\n")
        if with_tracks:
            for i in range(30):  # track 0 walks along +y, then track 1 along -x
                handle.write(f"{0.1 * i:.1f},0,2.0,{0.1 * i - 1.5:.2f},0,1\n")
            for i in range(20):
                handle.write(f"{4.0 + 0.1 * i:.1f},1,{3.0 - 0.1 * i:.2f},1.0,-1,0\n")
    with open(os.path.join(run_dir, "scan_points.csv"), "w") as handle:
        handle.write("t_s,x_m,y_m\n")
        for scan in range(3):
            for k in range(SCAN_POINTS // 3):
                handle.write(f"{0.5 * scan:.1f},4.5,{0.05 * k - 2.5:.3f}\n")  # a wall at x = 4.5


def make_results(root):
    """Case `bag` without truth (track metrics, two tracks) and case `sim` with truth (no track metrics)."""
    os.makedirs(root)
    cases = [{"case": "bag", "variant": "paper", "params": {}, "seeds": 1, "seed_values": [1],
              "metrics": {"track_count": make_fixture.aggregate([2.0]),
                          "locked_time_rate": make_fixture.aggregate([0.8])}},
             {"case": "sim", "variant": "paper", "params": {}, "seeds": 1, "seed_values": [1],
              "metrics": {"leader_id_accuracy": make_fixture.aggregate([0.9])}}]
    write_run(os.path.join(root, "runs", "bag", "paper", "1"), True)
    write_run(os.path.join(root, "runs", "sim", "paper", "1"), True)
    with open(os.path.join(root, "summary.json"), "w") as handle:
        json.dump({"schema_version": 1, "experiment": "track_fixture", "spec": {},
                   "context": make_fixture.context("Release"), "cases": cases}, handle)


class TrackFigures(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="leash-report-tracks-")
        cls.root = os.path.join(cls.tmp, "tracks")
        make_results(cls.root)
        cls.proc = subprocess.run(["/usr/bin/python3", REPORT, cls.root], capture_output=True, text=True, timeout=240)
        cls.report = os.path.join(cls.root, "report")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_a_track_view_for_the_case_without_truth_only(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        pngs = sorted(os.listdir(self.report))
        self.assertIn("tracks_bag_paper.png", pngs)
        self.assertNotIn("tracks_sim_paper.png", pngs)
        self.assertEqual([n for n in pngs if n.startswith("follow_paths")], [])  # header-only trajectories
        with open(os.path.join(self.report, "tracks_bag_paper.png"), "rb") as handle:
            self.assertEqual(handle.read(8), b"\x89PNG\r\n\x1a\n")
        with open(os.path.join(self.report, "index.html"), encoding="utf-8") as handle:
            self.assertIn("bag / paper: tracks", handle.read())

    def test_each_track_in_its_colour_over_the_faded_returns(self):
        from leash_report.figures import FigureMaker
        from leash_report.results import Results
        from leash_report.track_figures import track_colour, track_views
        import matplotlib.colors as mcolors
        import matplotlib.pyplot as plt
        seen = []
        original = plt.Figure.savefig

        def keep(fig, *args, **kwargs):
            top, timeline = fig.axes
            lines = [(ln.get_label(), mcolors.to_hex(ln.get_color()), len(ln.get_xdata())) for ln in top.get_lines()
                     if ln.get_label().startswith("track")]
            bars = [(mcolors.to_hex(ln.get_color()), tuple(ln.get_xdata()), tuple(ln.get_ydata()))
                    for ln in timeline.get_lines()]
            faded = [c.get_offsets().shape[0] for c in top.collections]
            seen.append((top.get_title(), lines, bars, faded))
            return original(fig, *args, **kwargs)
        plt.Figure.savefig = keep
        try:
            figures = track_views(FigureMaker(Results.load(self.root), tempfile.mkdtemp(dir=self.tmp)))
        finally:
            plt.Figure.savefig = original
        self.assertEqual([f.file for f in figures], ["tracks_bag_paper.png"])
        title, lines, bars, faded = seen[0]
        self.assertEqual(title, f"2 track(s) over {SCAN_POINTS} logged returns")
        c0, c1 = mcolors.to_hex(track_colour(0)), mcolors.to_hex(track_colour(1))
        self.assertNotEqual(c0, c1)
        self.assertEqual(lines, [("track 0", c0, 30), ("track 1", c1, 20)])
        self.assertEqual(bars, [(c0, (0.0, 2.9), (0, 0)), (c1, (4.0, 5.9), (1, 1))])
        self.assertEqual(faded, [SCAN_POINTS])


if __name__ == "__main__":
    unittest.main()
