#!/usr/bin/python3
"""The closed-loop figure of `leash report` (reports/leash_report/loop_figures.py) on a hand-made follow results
folder: per case one panel per variant with the leader's, the robot's and the other people's paths and the
tracker's estimates coloured by whom they were on, a mark where each stretch on someone else began; no figure
for a case whose runs logged no people.csv.

    /usr/bin/python3 tests/reports/test_loop_figures.py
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

UPDATES = 40  # tracker updates at 10 Hz
# Whom each update's estimate is on in variant `paper`: the leader, then someone else twice (two onsets), nobody.
PAPER_ON = ["leader"] * 10 + ["other"] * 5 + ["leader"] * 10 + ["other"] * 10 + ["nobody"] * 5


def write_run(run_dir, on, with_people):
    os.makedirs(run_dir)
    with open(os.path.join(run_dir, "trajectories.csv"), "w") as handle:
        handle.write("t_s,robot_x_m,robot_y_m,robot_yaw_rad,leader_x_m,leader_y_m,clearance_static_m,"
                     "clearance_people_m\n")
        for i in range(UPDATES):
            t = 0.1 * i
            handle.write(f"{t:.1f},{0.1 * i:.2f},0,0,{1.5 + 0.1 * i:.2f},0,2.0,{-0.1 if i == 20 else 1.0}\n")
    if with_people:
        with open(os.path.join(run_dir, "people.csv"), "w") as handle:
            handle.write("t_s,id,x_m,y_m,radius_m,leader\n")
            for i in range(UPDATES):
                t = 0.1 * i
                handle.write(f"{t:.1f},1,{1.5 + 0.1 * i:.2f},0,0.25,1\n")
                handle.write(f"{t:.1f},2,3.0,{-1.0 + 0.05 * i:.2f},0.25,0\n")
    with open(os.path.join(run_dir, "estimates.csv"), "w") as handle:
        handle.write("t_s,state,has_position,est_x_m,est_y_m,est_vx_mps,est_vy_mps,true_x_m,true_y_m,goal_valid,"
                     "goal_x_m,goal_y_m,cmd_vx_mps,cmd_vy_mps,cmd_yaw_rate_radps,tracker_ran,leader_id,on_id,error_m\n")
        for i, who in enumerate(on):
            t = 0.1 * i
            ex = 1.5 + 0.1 * i if who == "leader" else 3.0
            ey = 0.0 if who == "leader" else (-1.0 + 0.05 * i if who == "other" else 4.0)
            on_id = {"leader": "1", "other": "2", "nobody": ""}[who]
            handle.write(f"{t:.1f},locked,1,{ex:.2f},{ey:.2f},0,0,{1.5 + 0.1 * i:.2f},0,1,0,0,0,0,0,1,1,{on_id},0.1\n")
            handle.write(f"{t + 0.02:.2f},locked,1,{ex:.2f},{ey:.2f},0,0,0,0,1,0,0,0,0,0,0,1,,\n")  # planner-only row


def make_results(root):
    """Case `loop` (variants paper and oracle, people logged) and case `old` (no people.csv)."""
    os.makedirs(root)
    cases = []
    for case, variant in (("loop", "paper"), ("loop", "oracle"), ("old", "paper")):
        cases.append({"case": case, "variant": variant, "params": {}, "seeds": 1, "seed_values": [1],
                      "metrics": {"leader_id_accuracy": make_fixture.aggregate([0.5])}})
        on = PAPER_ON if variant == "paper" else ["leader"] * UPDATES
        write_run(os.path.join(root, "runs", case, variant, "1"), on, case == "loop")
    with open(os.path.join(root, "summary.json"), "w") as handle:
        json.dump({"schema_version": 1, "experiment": "loop_fixture", "spec": {},
                   "context": make_fixture.context("Release"), "cases": cases}, handle)


class LoopFigures(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="leash-report-loop-")
        cls.root = os.path.join(cls.tmp, "loop")
        make_results(cls.root)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_the_report_draws_it_for_the_case_with_people_only(self):
        proc = subprocess.run(["/usr/bin/python3", REPORT, self.root], capture_output=True, text=True, timeout=240)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        pngs = sorted(os.listdir(os.path.join(self.root, "report")))
        self.assertIn("closed_loop_loop.png", pngs)
        self.assertNotIn("closed_loop_old.png", pngs)
        with open(os.path.join(self.root, "report", "index.html"), encoding="utf-8") as handle:
            self.assertIn("loop: the closed loop from above", handle.read())

    def test_estimates_coloured_by_whom_they_were_on_and_wrong_stretches_marked(self):
        from leash_report.figures import IDENTITY_CODES, FigureMaker
        from leash_report.loop_figures import closed_loop_views
        from leash_report.results import Results
        import matplotlib.colors as mcolors
        import matplotlib.pyplot as plt
        seen = []
        original = plt.Figure.savefig

        def keep(fig, *args, **kwargs):
            panels = []
            for ax in fig.axes:
                if not ax.get_visible():
                    continue
                scatters = {c.get_label(): (c.get_offsets().shape[0], mcolors.to_hex(c.get_facecolor()[0]))
                            for c in ax.collections if not c.get_label().startswith("_")}
                lines = {ln.get_label(): len(ln.get_xdata()) for ln in ax.get_lines()
                         if not ln.get_label().startswith("_")}
                panels.append((ax.get_title(), scatters, lines))
            seen.append(panels)
            return original(fig, *args, **kwargs)
        plt.Figure.savefig = keep
        try:
            figures = closed_loop_views(FigureMaker(Results.load(self.root), tempfile.mkdtemp(dir=self.tmp)))
        finally:
            plt.Figure.savefig = original
        self.assertEqual([f.file for f in figures], ["closed_loop_loop.png"])
        (paper_title, paper, paper_lines), (oracle_title, oracle, _) = seen[0]
        self.assertEqual(paper_title, "paper (seed 1), 38 % of estimates on someone else")
        self.assertEqual(oracle_title, "oracle (seed 1), 0 % of estimates on someone else")
        colours = {label: mcolors.to_hex(colour) for label, colour in IDENTITY_CODES}
        # Only the tracker's own updates (tracker_ran = 1), not the planner-only rows.
        self.assertEqual(paper["estimate on the leader"], (20, colours["on the leader"]))
        self.assertEqual(paper["estimate on someone else"], (15, colours["on someone else"]))
        self.assertEqual(paper["estimate on nobody"], (5, colours["on nobody"]))
        self.assertEqual(paper["on someone else from here"][0], 2)
        self.assertNotIn("on someone else from here", oracle)
        self.assertEqual(oracle["estimate on the leader"][0], UPDATES)
        self.assertEqual(paper_lines["leader"], UPDATES)
        self.assertEqual(paper_lines["robot"], UPDATES)
        self.assertEqual(paper_lines["other people"], UPDATES)  # person 2 only: the leader is drawn as the leader
        self.assertEqual(paper_lines["robot in contact"], 1)


if __name__ == "__main__":
    unittest.main()
