#!/usr/bin/python3
"""Top-down picture of a recorded episode (datasets/recorded/EPISODE_FORMAT.md), so a person can check
a scene by eye: the static world (walls, boxes, cylinders from truth_world.json), every person's
trajectory (the leader's in red), the robot's path with its footprint drawn every few seconds, the
beacon, and one LiDAR scan transformed into the world with the robot's true pose at that scan.

Usage: scene_figure.py EPISODE_DIR [--out FILE.png] [--scan K] [--title TEXT]
Needs the episode's ground truth (truth.csv, truth_people.csv); truth_world.json is optional (without
it the static world is not drawn). Exit code 2 with a message for a folder that is not an episode.
"""

import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle, Polygon  # noqa: E402
import numpy as np  # noqa: E402

PCD_DTYPE = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("range", "<f4"), ("azimuth", "<f4"),
                      ("ring", "<u2"), ("valid", "u1"), ("hit_id", "<i4")])
CLASS_COLOURS = {"wall": "#555555", "obstacle": "#8c564b", "furniture": "#d08c3c"}


def fail(message):
    print(f"scene_figure: {message}", file=sys.stderr)
    sys.exit(2)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def read_pcd(path):
    """The records of a binary leash LiDAR PCD (EPISODE_FORMAT.md)."""
    with open(path, "rb") as f:
        data = f.read()
    marker = b"DATA binary\n"
    at = data.find(marker)
    if at < 0:
        fail(f"{path}: not a binary PCD")
    points = 0
    for line in data[:at].decode("ascii", "replace").splitlines():
        if line.startswith("POINTS"):
            points = int(line.split()[1])
    return np.frombuffer(data, dtype=PCD_DTYPE, count=points, offset=at + len(marker))


def pose_matrix(pose):
    """(R 3x3, p 3) of an episode.json pose."""
    return np.array(pose["R"], dtype=float).reshape(3, 3), np.array(pose["p"], dtype=float)


def rect_corners(cx, cy, hx, hy, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    return [(cx + c * x - s * y, cy + s * x + c * y) for x, y in ((hx, hy), (-hx, hy), (-hx, -hy), (hx, -hy))]


def draw_world(ax, world):
    """Static boxes (floating ones, such as a lintel or a table top, light and dashed so what is under
    them stays visible) and cylinders."""
    floating = False
    for b in world.get("boxes", []):
        cx, cy, cz = b["center_m"]
        hx, hy, hz = b["half_size_m"]
        colour = CLASS_COLOURS.get(b["class"], "#8c564b")
        lifted = cz - hz > 0.05
        floating = floating or lifted
        ax.add_patch(Polygon(rect_corners(cx, cy, hx, hy, b["yaw_rad"]), closed=True, facecolor=colour,
                             edgecolor="black", linewidth=0.5, alpha=0.25 if lifted else 0.8,
                             linestyle="--" if lifted else "-", zorder=1 if lifted else 2))
    if floating:
        ax.add_patch(Polygon([(0, 0)], closed=True, facecolor="#999999", alpha=0.25, edgecolor="black",
                             linestyle="--", label="above the ground (lintel, table top, seat)"))
    for c in world.get("cylinders", []):
        x, y = c["center_m"]
        colour = CLASS_COLOURS.get(c["class"], "#d08c3c")
        # thin legs are drawn at least 4 cm wide so they stay visible; their true radius is in the legend text
        ax.add_patch(Circle((x, y), max(c["radius_m"], 0.04), facecolor=colour, edgecolor="black", linewidth=0.5,
                            zorder=3))


def replayed_crowd(meta):
    """The file name of the ETH/UCY recording the episode's people were replayed from (from the spec the
    episode was recorded with), or None: labels that name data come from the data used."""
    try:
        spec = json.loads(meta["info"]["spec"])
        replay = spec["scene"]["people"]["replay"]
    except (KeyError, TypeError, ValueError):
        return None
    if not isinstance(replay, dict) or not replay.get("enabled") or not replay.get("path"):
        return None
    return os.path.basename(str(replay["path"]))


def draw(ep, scan=-1, title=None):
    """The figure of episode folder `ep` as (fig, ax); `scan` the LiDAR scan to draw (-1: the middle one).
    Exits with code 2 and a message for a folder that is not an episode with ground truth."""
    meta_path = os.path.join(ep, "episode.json")
    if not os.path.isfile(meta_path):
        fail(f"{ep}: not a complete episode: episode.json is missing")
    with open(meta_path) as f:
        meta = json.load(f)
    if not meta.get("has_ground_truth"):
        fail(f"{ep}: the episode has no ground truth (truth.csv); nothing to draw the scene from")
    truth = read_csv(os.path.join(ep, "truth.csv"))
    people_rows = read_csv(os.path.join(ep, "truth_people.csv"))
    world = {}
    world_path = os.path.join(ep, "truth_world.json")
    if os.path.isfile(world_path):
        with open(world_path) as f:
            world = json.load(f)
    sensors = meta["sensors"]
    step_ns = int(meta["info"]["step_ns"])
    start_ns = int(meta["info"]["start_ns"])

    fig, ax = plt.subplots(figsize=(8.5, 7.0))
    draw_world(ax, world)

    # People: one line per id; the leader red and thick.
    tracks = {}
    leader_ids = set()
    for r in people_rows:
        pid = int(r["id"])
        tracks.setdefault(pid, []).append((float(r["x_m"]), float(r["y_m"])))
        if r["is_leader"] == "1":
            leader_ids.add(pid)
    for pid, pts in tracks.items():
        a = np.array(pts)
        if pid in leader_ids:
            ax.plot(a[:, 0], a[:, 1], color="#d62728", linewidth=2.2, zorder=5, label=f"leader (id {pid})")
            ax.plot(a[0, 0], a[0, 1], "o", color="#d62728", zorder=6)
        else:
            ax.plot(a[:, 0], a[:, 1], color="#1f77b4", linewidth=0.8, alpha=0.6, zorder=4)
            ax.plot(a[-1, 0], a[-1, 1], ".", color="#1f77b4", alpha=0.6, zorder=4)
    if tracks and len(tracks) > len(leader_ids):
        ax.plot([], [], color="#1f77b4", linewidth=0.8, label=f"other people ({len(tracks) - len(leader_ids)})")

    # Robot path and footprints every ~5 s.
    xy = np.array([(float(r["x_m"]), float(r["y_m"])) for r in truth])
    yaw = np.array([float(r["yaw_rad"]) for r in truth])
    ax.plot(xy[:, 0], xy[:, 1], color="black", linewidth=1.8, zorder=7, label="robot path")
    fp = sensors["footprint"]
    every = max(1, int(round(5e9 / step_ns)))
    for k in list(range(0, len(truth), every)) + [len(truth) - 1]:
        ax.add_patch(Polygon(rect_corners(xy[k, 0], xy[k, 1], fp["length_m"] / 2, fp["width_m"] / 2, yaw[k]),
                             closed=True, fill=False, edgecolor="black", linewidth=0.8, zorder=7))
    # Collisions on top of everything else (the footprints and the scan's pose marker must not hide
    # them), people and static obstacles apart, each with its number of contact episodes.
    for column, colour, what in (("collision_people", "#e7298a", "a person"),
                                 ("collision_static", "#ff7f0e", "a static obstacle")):
        steps = [k for k, r in enumerate(truth) if r[column] == "1"]
        if not steps:
            continue
        episodes = sum(1 for k in steps if k == 0 or truth[k - 1][column] != "1")
        ax.plot(xy[steps, 0], xy[steps, 1], "x", color=colour, markersize=7, markeredgewidth=1.6, zorder=20,
                label=f"in collision with {what} ({episodes} contact{'s' if episodes != 1 else ''}, "
                      f"{len(steps) * step_ns / 1e9:.1f} s)")

    # One LiDAR scan in the world frame.
    scans = read_csv(os.path.join(ep, "lidar.csv")) if sensors.get("has_lidar") else []
    if scans:
        k = scan if 0 <= scan < len(scans) else len(scans) // 2
        row = scans[k]
        pts = read_pcd(os.path.join(ep, row["file"]))
        pts = pts[pts["valid"] == 1]
        t = int(row["t_ns"])
        step = min(max(0, (t - start_ns) // step_ns - 1), len(truth) - 1)  # truth row with t_ns == t
        for j in range(max(0, step - 2), min(len(truth), step + 3)):
            if int(truth[j]["t_ns"]) == t:
                step = j
        R_RL, p_RL = pose_matrix(sensors["lidar"]["X_RL"])
        p_L = np.stack([pts["x"], pts["y"], pts["z"]], axis=1).astype(float)
        p_R = p_L @ R_RL.T + p_RL
        keep = p_R[:, 2] > 0.05  # drop ground returns so obstacles stand out
        c, s = math.cos(yaw[step]), math.sin(yaw[step])
        wx = xy[step, 0] + c * p_R[keep, 0] - s * p_R[keep, 1]
        wy = xy[step, 1] + s * p_R[keep, 0] + c * p_R[keep, 1]
        ax.scatter(wx, wy, s=1.0, color="#2ca02c", zorder=8, label=f"LiDAR scan {k} at t = {t / 1e9:.1f} s (above ground)")
        ax.plot(xy[step, 0], xy[step, 1], "s", color="#2ca02c", markersize=7, markerfacecolor="none",
                markeredgewidth=1.5, zorder=9)

    # Frame the scene on what moved plus the static world.
    all_x = list(xy[:, 0])
    all_y = list(xy[:, 1])
    for pts in tracks.values():
        a = np.array(pts)
        inside = (np.abs(a[:, 0]) < 1e5) & (np.abs(a[:, 1]) < 1e5)
        all_x += list(a[inside, 0])
        all_y += list(a[inside, 1])
    for b in world.get("boxes", []):
        all_x.append(b["center_m"][0])
        all_y.append(b["center_m"][1])
    pad = 1.5
    ax.set_xlim(min(all_x) - pad, max(all_x) + pad)
    ax.set_ylim(min(all_y) - pad, max(all_y) + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("world x [m]")
    ax.set_ylabel("world y [m]")
    duration = len(truth) * step_ns / 1e9
    default_title = f"{meta['info'].get('name', ep)}: {duration:.0f} s, seed {meta['info'].get('seed')}"
    crowd = replayed_crowd(meta)
    if crowd:
        default_title += f"\npeople replayed from {crowd}"
    ax.set_title(title or default_title)
    # Beside the axes, so that it covers nothing of the scene.
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, framealpha=0.85, borderaxespad=0)
    ax.grid(True, alpha=0.3)
    return fig, ax


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("episode")
    ap.add_argument("--out", default=None, help="PNG path (default EPISODE/scene.png)")
    ap.add_argument("--scan", type=int, default=-1, help="index of the LiDAR scan to draw (default: the middle one)")
    ap.add_argument("--title", default=None)
    args = ap.parse_args()
    fig, _ = draw(args.episode, args.scan, args.title)
    out = args.out or os.path.join(args.episode, "scene.png")
    fig.savefig(out, dpi=110, bbox_inches="tight")
    print(out)


if __name__ == "__main__":
    main()
