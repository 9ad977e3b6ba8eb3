"""Track figures of follow runs without ground truth (a recording, e.g. the ROS1 laser bag of
experiments/specs/tracking_ros1_bag.yaml; issue 9, item 6), beside the report's other figures.

- track_views: per (case, variant) whose metrics hold the truth-free track metrics (track_count, which the
  follow kind reports only without ground truth), the first seed's top-down view in the tracker's odometry
  frame O: the logged LiDAR returns faded (scan_points.csv, one scan every output.scan_points_period_s),
  every track in its own colour with its start (circle) and end (cross), the sensor at the origin; beside
  it, when each track was held.

Inputs per run (experiments/include/leash/experiments/observers.h): tracks.csv (t_s, track_id, x_m, y_m,
vx_mps, vy_mps; O), scan_points.csv (t_s, x_m, y_m; O, optional).
"""

import numpy as np

from .figures import Figure, plt, slug

TRACKS_CSV = "tracks.csv"
SCAN_POINTS_CSV = "scan_points.csv"
MAX_SCAN_POINTS = 200_000  # more returns are drawn as an even subsample
_TRACK_COLOURS = plt.get_cmap("tab10").colors


def track_colour(track_id):
    """The colour of track `track_id` (ids cycle through ten colours)."""
    return _TRACK_COLOURS[int(track_id) % len(_TRACK_COLOURS)]


def _has_own_tracks(results, case, variant):
    entry = results.entry(case, variant)
    return entry is not None and "track_count" in (entry.metrics or {})


def track_views(maker):
    """The top-down track view per (case, variant) with truth-free track metrics and a tracks.csv, first seed."""
    results = maker.results
    figures = []
    for case in results.case_names:
        for variant in results.variants_of(case):
            if not _has_own_tracks(results, case, variant):
                continue
            tracks = results.load_csv(case, variant, TRACKS_CSV)
            if not tracks:
                continue
            seed, table = tracks[0]
            scans = dict(results.load_csv(case, variant, SCAN_POINTS_CSV)).get(seed)
            t, ids = table.get("t_s"), table.get("track_id")
            x, y = table.get("x_m"), table.get("y_m")
            if t is None or ids is None or x is None or y is None:
                continue
            fig, (top, timeline) = plt.subplots(1, 2, figsize=(12.5, 6.0), gridspec_kw={"width_ratios": [3, 2]})
            points = 0
            if scans is not None and scans.get("x_m") is not None and scans.get("y_m") is not None:
                sx, sy = scans.get("x_m"), scans.get("y_m")
                keep = np.isfinite(sx) & np.isfinite(sy)
                sx, sy = sx[keep], sy[keep]
                points = sx.size
                if sx.size > MAX_SCAN_POINTS:
                    pick = np.linspace(0, sx.size - 1, MAX_SCAN_POINTS).astype(int)
                    sx, sy = sx[pick], sy[pick]
                top.scatter(sx, sy, s=1.0, color="0.55", alpha=0.15, linewidths=0, zorder=1)
                top.plot([], [], ".", color="0.55", label="LiDAR returns (logged scans)")
            top.plot(0.0, 0.0, "^", color="black", ms=9, zorder=6, label="sensor")
            track_ids = [int(i) for i in np.unique(ids[np.isfinite(ids)])]
            for k in track_ids:
                m = ids == k
                colour = track_colour(k)
                top.plot(x[m], y[m], "-", color=colour, lw=1.3, zorder=4,
                         label=f"track {k}" if len(track_ids) <= 10 else None)
                top.plot(x[m][0], y[m][0], "o", color=colour, ms=6, zorder=5)
                top.plot(x[m][-1], y[m][-1], "x", color=colour, ms=7, mew=2, zorder=5)
                timeline.plot([t[m][0], t[m][-1]], [k, k], "-", color=colour, lw=6, solid_capstyle="butt")
            top.set_aspect("equal")
            top.set_xlabel("x in O [m] (the laser's frame at its first pose)")
            top.set_ylabel("y in O [m]")
            top.set_title(f"{len(track_ids)} track(s) over {points} logged returns")
            top.legend(loc="upper right", fontsize=8, framealpha=0.85)
            timeline.set_xlabel("time [s]")
            timeline.set_ylabel("track id")
            timeline.set_yticks(track_ids)
            timeline.set_ylim(-0.6, max(track_ids, default=0) + 0.6)
            timeline.set_title("when each track was held")
            timeline.grid(True, axis="x", alpha=0.3)
            fig.suptitle(f"{case} / {variant}, seed {seed}: the tracker's own tracks (no ground truth)")
            fig.tight_layout()
            name = maker._save(fig, f"tracks_{slug(case)}_{slug(variant)}.png")
            figures.append(Figure(
                name, f"{case} / {variant}: tracks",
                "Top-down, in the tracker's odometry frame O: the LiDAR returns of the logged scans (scan_points.csv, "
                "faded grey), each track (tracks.csv: a run of tracker updates in state locked) in its own colour "
                "from its start (circle) to its end (cross), the sensor (triangle); right, the time each track was "
                "held. Without ground truth nothing says whom a track followed: the tracks and the metrics "
                "track_count, track_length_*, track_path_max_m and locked_time_rate are what can be measured.",
                case))
    return figures
