#!/usr/bin/python3
"""reports/scene_figure.py on a small hand-made episode: collisions are drawn above everything else
(they were hidden under the robot's footprint and the scan's pose marker), the legend stands beside the
scene instead of over it, and the title names the crowd file the people were replayed from (the label
follows the data, not the spec's case name).

Usage: test_scene_figure.py (from the repository root or anywhere: paths are relative to this file)
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "reports", "scene_figure.py")
sys.path.insert(0, os.path.dirname(SCRIPT))
import numpy as np  # noqa: E402
import scene_figure  # noqa: E402

STEP_NS = 5_000_000


def write_scan(folder, t_ns):
    """One LiDAR scan (a few returns) in the episode's binary PCD layout, listed in lidar.csv."""
    os.makedirs(os.path.join(folder, "lidar"), exist_ok=True)
    points = np.zeros(3, dtype=scene_figure.PCD_DTYPE)
    points["x"], points["z"], points["valid"] = [1.0, 2.0, 3.0], 0.5, 1
    header = ("VERSION .7\nFIELDS x y z range azimuth ring valid hit_id\nSIZE 4 4 4 4 4 2 1 4\n"
              "TYPE F F F F F U U I\nCOUNT 1 1 1 1 1 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA binary\n")
    with open(os.path.join(folder, "lidar", "0.pcd"), "wb") as f:
        f.write(header.encode("ascii") + points.tobytes())
    with open(os.path.join(folder, "lidar.csv"), "w") as f:
        f.write(f"t_ns,file\n{t_ns},lidar/0.pcd\n")


def write_episode(folder, replay_path=None, collide_at=(8, 9), static_at=()):
    """Ten steps: the robot moves along x; the leader walks ahead; a bystander stands where the robot
    ends; one LiDAR scan at the last step. Steps in `collide_at` overlap the bystander, steps in
    `static_at` an obstacle."""
    os.makedirs(folder, exist_ok=True)
    write_scan(folder, 10 * STEP_NS)
    spec = {"scene": {"people": {"replay": {"enabled": replay_path is not None, "path": replay_path or ""}}}}
    meta = {"format": "leash-episode", "format_version": 1, "has_ground_truth": True, "num_steps": 10,
            "info": {"name": "test/figure", "seed": 7, "spec": json.dumps(spec), "start_ns": 0, "step_ns": STEP_NS},
            "sensors": {"has_lidar": True, "footprint": {"length_m": 0.9, "width_m": 0.5, "height_m": 0.7},
                        "lidar": {"X_RL": {"R": [1, 0, 0, 0, 1, 0, 0, 0, 1], "p": [0, 0, 0.5]}}}}
    with open(os.path.join(folder, "episode.json"), "w") as f:
        json.dump(meta, f)
    with open(os.path.join(folder, "truth.csv"), "w") as f:
        f.write("step,t_ns,x_m,y_m,yaw_rad,collision_static,collision_people\n")
        for k in range(10):
            f.write(f"{k},{(k + 1) * STEP_NS},{0.1 * k},0,0,{int(k in static_at)},{int(k in collide_at)}\n")
    with open(os.path.join(folder, "truth_people.csv"), "w") as f:
        f.write("step,id,x_m,y_m,is_leader\n")
        for k in range(10):
            f.write(f"{k},1,{2 + 0.1 * k},0,1\n{k},2,1.0,0,0\n")


class SceneFigure(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="leash_scene_figure_")

    def test_collisions_are_drawn_above_everything(self):
        ep = os.path.join(self.dir, "ep")
        write_episode(ep, static_at=(3,))
        fig, ax = scene_figure.draw(ep)
        marks = {line.get_label(): line for line in ax.get_lines() if "in collision" in line.get_label()}
        self.assertEqual(sorted(marks), ["in collision with a person (1 contact, 0.0 s)",
                                         "in collision with a static obstacle (1 contact, 0.0 s)"])
        top = max(a.get_zorder() for a in ax.get_children() if a not in marks.values())
        for line in marks.values():
            self.assertGreater(line.get_zorder(), top)

    def test_contacts_count_overlap_starts(self):
        ep = os.path.join(self.dir, "ep2")
        write_episode(ep, collide_at=(2, 3, 6))
        _, ax = scene_figure.draw(ep)
        labels = [line.get_label() for line in ax.get_lines() if "in collision" in line.get_label()]
        self.assertEqual(labels, ["in collision with a person (2 contacts, 0.0 s)"])

    def test_the_legend_stands_beside_the_scene(self):
        ep = os.path.join(self.dir, "ep3")
        write_episode(ep)
        fig, ax = scene_figure.draw(ep)
        fig.canvas.draw()
        legend = ax.get_legend().get_window_extent()
        self.assertGreaterEqual(legend.x0, ax.get_window_extent().x1)

    def test_the_title_names_the_replayed_file(self):
        ep = os.path.join(self.dir, "ep4")
        write_episode(ep, replay_path="../data/biwi_hotel.txt")
        _, ax = scene_figure.draw(ep)
        self.assertIn("people replayed from biwi_hotel.txt", ax.get_title())
        plain = os.path.join(self.dir, "ep5")
        write_episode(plain)
        _, ax = scene_figure.draw(plain)
        self.assertNotIn("replayed", ax.get_title())

    def test_a_folder_that_is_no_episode_is_exit_2(self):
        r = subprocess.run([sys.executable, SCRIPT, self.dir], capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)
        self.assertIn("not a complete episode: episode.json is missing", r.stderr)


if __name__ == "__main__":
    unittest.main()
