#!/usr/bin/python3
"""The navigation figures of `leash report` (reports/leash_report/nav_figures.py) on a hand-made follow
results folder: the planner's top-down view per (case, planner with a planner log) with the cells of the
chosen snapshots, and the box plots of the navigation metrics per case; none for an experiment without
them.

    /usr/bin/python3 tests/reports/test_nav_figures.py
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

SNAPSHOTS = (0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0)


def cells_at(t):
    """The fixture's cells at snapshot t: 2 + t fine cells and one coarse cell."""
    rows = [(0.1 * i + 3.0, 0.05, 0.35, 0.1) for i in range(2 + int(t))]
    rows.append((4.2, 1.0, 0.4, 0.8))
    return rows


def write_run(run_dir, with_trace):
    os.makedirs(run_dir)
    with open(os.path.join(run_dir, "world.json"), "w") as handle:
        json.dump({"ground": True, "cylinders": [], "boxes": []}, handle)
    with open(os.path.join(run_dir, "trajectories.csv"), "w") as handle:
        handle.write("t_s,robot_x_m,robot_y_m,robot_yaw_rad,leader_x_m,leader_y_m,clearance_static_m,"
                     "clearance_people_m\n")
        for i in range(100):
            handle.write(f"{0.1 * i:.1f},{0.05 * i:.2f},0,0,{0.05 * i + 1.5:.2f},0,0.5,1.0\n")
    with open(os.path.join(run_dir, "planner_log.csv"), "w") as handle:
        handle.write("t_s,robot_x_m,robot_y_m,robot_yaw_rad,planned,goal_x_m,goal_y_m,a_goal_x,a_goal_y,a_static_x,"
                     "a_static_y,a_people_x,a_people_y,a_total_x,a_total_y,cells,cells_active,people_boxes\n")
        if with_trace:
            for i in range(500):
                t = 0.02 * i
                handle.write(f"{t:.2f},{0.5 * t:.3f},0,0,1,{0.5 * t + 1.0:.3f},0,25,0,-12,1,0,0,5,0.3,"
                             f"{len(cells_at(int(t)))},3,0\n")
    with open(os.path.join(run_dir, "planner_cells.csv"), "w") as handle:
        handle.write("t_s,x_m,y_m,z_m,size_m\n")
        if with_trace:
            for t in SNAPSHOTS:
                for x, y, z, s in cells_at(t):
                    handle.write(f"{t:.2f},{x:.3f},{y:.3f},{z:.3f},{s:.3f}\n")


def make_results(root, navigation, variant_key="pipeline.planner.type"):
    """Variants rmp (with a planner trace) and beacon_only (headers only), chosen through `variant_key`;
    navigation metrics if asked."""
    os.makedirs(root)
    cases = []
    for variant in ("rmp", "beacon_only"):
        metrics = {"collisions_static": make_fixture.aggregate([0.0, 1.0])}
        if navigation:
            metrics["runtime_navigation_cores"] = make_fixture.aggregate([0.09, 0.1] if variant == "rmp"
                                                                         else [0.004, 0.005])
            metrics["stuck_time_s"] = make_fixture.aggregate([1.0, 2.5])
            if variant == "rmp":
                metrics["obstacle_cells_mean"] = make_fixture.aggregate([40.0, 55.0])
        cases.append({"case": "door", "variant": variant, "params": {variant_key: variant}, "seeds": 2,
                      "seed_values": [1, 2],
                      "metrics": metrics})
        for seed in (1, 2):
            write_run(os.path.join(root, "runs", "door", variant, str(seed)), navigation and variant == "rmp")
    with open(os.path.join(root, "summary.json"), "w") as handle:
        json.dump({"schema_version": 1, "experiment": "nav_fixture", "spec": {},
                   "context": make_fixture.context("Release"), "cases": cases}, handle)


class NavigationFigures(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="leash-report-nav-")
        cls.root = os.path.join(cls.tmp, "nav")
        make_results(cls.root, navigation=True)
        cls.proc = subprocess.run(["/usr/bin/python3", REPORT, cls.root], capture_output=True, text=True, timeout=240)
        cls.report = os.path.join(cls.root, "report")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_a_view_for_the_planner_with_a_trace_and_box_plots_per_case(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        pngs = sorted(n for n in os.listdir(self.report) if n.startswith("navigation_"))
        self.assertEqual(pngs, ["navigation_metrics_door.png", "navigation_view_door_rmp.png"])
        for name in pngs:
            with open(os.path.join(self.report, name), "rb") as handle:
                self.assertEqual(handle.read(8), b"\x89PNG\r\n\x1a\n")
        with open(os.path.join(self.report, "index.html"), encoding="utf-8") as handle:
            html = handle.read()
        self.assertIn("door / rmp: the planner&#x27;s view", html)
        self.assertIn("door: navigation metrics per planner", html)

    def test_views_show_the_chosen_snapshots_cells_and_boxes_the_metrics(self):
        from leash_report.figures import FigureMaker
        from leash_report.nav_figures import navigation_boxplots, navigation_views
        from leash_report.results import Results
        import matplotlib.pyplot as plt
        titles = []
        original = plt.Figure.savefig

        def keep_titles(fig, *args, **kwargs):
            titles.append([ax.get_title() for ax in fig.axes if ax.get_visible()])
            return original(fig, *args, **kwargs)
        plt.Figure.savefig = keep_titles
        try:
            maker = FigureMaker(Results.load(self.root), tempfile.mkdtemp(dir=self.tmp))
            navigation_views(maker)
            navigation_boxplots(maker)
        finally:
            plt.Figure.savefig = original
        # Snapshots at 30, 55 and 80 % of the ten: t = 3, 5, 7 s, with 2 + t fine cells and one coarse.
        self.assertEqual(titles[0], ["t = 3.0 s: 6 cells", "t = 5.0 s: 8 cells", "t = 7.0 s: 10 cells"])
        self.assertEqual(titles[1], ["collisions_static", "stuck_time_s", "obstacle_cells_mean",
                                     "runtime_navigation_cores"])

    def test_no_navigation_figure_without_planner_logs_or_navigation_metrics(self):
        root = os.path.join(self.tmp, "plain")
        make_results(root, navigation=False)
        proc = subprocess.run(["/usr/bin/python3", REPORT, root], capture_output=True, text=True, timeout=240)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertEqual([n for n in os.listdir(os.path.join(root, "report")) if n.startswith("navigation_")], [])

    def test_no_box_plots_where_the_variants_are_trackers(self):
        # A tracking experiment moves the robot the same way in every variant: its navigation metrics are
        # equal by construction and there is nothing to compare per planner.
        from leash_report.figures import FigureMaker
        from leash_report.nav_figures import navigation_boxplots
        from leash_report.results import Results
        root = os.path.join(self.tmp, "trackers")
        make_results(root, navigation=True, variant_key="pipeline.tracker.type")
        maker = FigureMaker(Results.load(root), tempfile.mkdtemp(dir=self.tmp))
        self.assertEqual(navigation_boxplots(maker), [])


if __name__ == "__main__":
    unittest.main()
