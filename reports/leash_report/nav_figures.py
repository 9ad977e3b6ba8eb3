"""Navigation figures of follow runs (issue 10, item 7), beside the report's other figures.

- navigation_views: per case and planner with a planner log, the paper's top-down view (its Fig. "We
  modify waverider ...", panel C) of the first seed at three time steps: the obstacle cells the planner
  received at their resolutions, the leader's and the robot's true paths, and at the time step (and
  faintly every 2 s before it) the goal's pull and the obstacles' push as arrows from the robot.
- navigation_boxplots: per case, one box per planner of each navigation metric over the seeds.

Inputs per run (experiments/include/leash/experiments/observers.h): planner_log.csv (one row per planner
call: true pose, the goal, the planar accelerations a_goal / a_static / a_people in W), planner_cells.csv
(t_s, x_m, y_m, z_m, size_m: the cells of one call about once a second, in W), trajectories.csv,
world.json.
"""

import numpy as np
from matplotlib.patches import Rectangle

from .figures import Figure, _draw_world, plt, slug
from .results import TRAJECTORIES_CSV, WORLD_JSON

PLANNER_LOG_CSV = "planner_log.csv"
PLANNER_CELLS_CSV = "planner_cells.csv"
# The navigation metrics of issue 10 item 5, in the order the box plots show them.
NAV_METRICS = ("collisions_static", "collisions_people", "min_clearance_static_m", "min_clearance_people_m",
               "intimate_time_s", "success", "follow_distance_error_mean_m", "path_length_m", "jerk_rms",
               "stuck_time_s", "obstacle_cells_mean", "runtime_planner_p95_ms", "runtime_navigation_cores")
ARROW_SCALE_S2 = 0.04  # metres of arrow per m/s^2
ARROW_MAX_M = 1.5  # longer arrows are cut to this length
FOOTPRINT_TOP_M = 0.8  # cells starting above this are drawn faint (the planner leaves them out above the base)
_CELL_COLOURS = ("#1b7837", "#5aae61", "#a6dba0", "#d9f0d3", "#f7f7f7")  # by tree height 0, 1, 2, 3, >= 4


def _snapshot_times(cells):
    t = cells.get("t_s")
    if t is None or not t.size:
        return []
    times = np.unique(t[np.isfinite(t)])
    if times.size <= 3:
        return list(times)
    return [times[int(round(f * (times.size - 1)))] for f in (0.3, 0.55, 0.8)]


def _arrow(ax, x, y, a, colour, alpha=1.0, width=0.012):
    dx, dy = ARROW_SCALE_S2 * a[0], ARROW_SCALE_S2 * a[1]
    if not (np.isfinite(dx) and np.isfinite(dy)) or dx * dx + dy * dy < 1e-8:
        return
    length = np.hypot(dx, dy)
    if length > ARROW_MAX_M:
        dx, dy = dx * ARROW_MAX_M / length, dy * ARROW_MAX_M / length
    ax.arrow(x, y, dx, dy, width=width, head_width=4 * width, length_includes_head=True, color=colour, alpha=alpha,
             zorder=7, linewidth=0)


def _row(log, t):
    times = log.get("t_s")
    if times is None or not times.size:
        return None
    return int(np.argmin(np.abs(times - t)))


def _draw_cells(ax, cells, t):
    m = cells.get("t_s") == t
    x, y, z, s = (cells.get(k)[m] for k in ("x_m", "y_m", "z_m", "size_m"))
    order = np.argsort(-s)  # coarse cells under fine ones
    finest = np.nanmin(s) if s.size else 0.1
    for i in order:
        height = int(max(0, round(np.log2(s[i] / finest)))) if finest > 0 else 0
        above = z[i] - 0.5 * s[i] > FOOTPRINT_TOP_M
        ax.add_patch(Rectangle((x[i] - 0.5 * s[i], y[i] - 0.5 * s[i]), s[i], s[i],
                               facecolor=_CELL_COLOURS[min(height, len(_CELL_COLOURS) - 1)],
                               edgecolor="#00441b", linewidth=0.4, alpha=0.15 if above else 0.7, zorder=3))
    return int(m.sum())


def navigation_views(maker):
    """The top-down planner view per (case, planner with a planner log), first seed, three time steps."""
    results = maker.results
    figures = []
    for case in results.case_names:
        for variant in results.variants_of(case):
            logs = results.load_csv(case, variant, PLANNER_LOG_CSV)
            cells = results.load_csv(case, variant, PLANNER_CELLS_CSV)
            paths = results.load_csv(case, variant, TRAJECTORIES_CSV)
            if not logs or not cells or not paths:
                continue
            seed, log = logs[0]
            cell_table = dict(cells).get(seed)
            path = dict(paths).get(seed)
            if cell_table is None or path is None or log.get("t_s") is None or not log.get("t_s").size:
                continue
            times = _snapshot_times(cell_table)
            if not times:
                continue
            world = results.load_json(case, variant, WORLD_JSON) or {}
            fig, axes = plt.subplots(1, len(times), figsize=(5.4 * len(times), 5.0), squeeze=False)
            rx, ry = path.get("robot_x_m"), path.get("robot_y_m")
            lx, ly = path.get("leader_x_m"), path.get("leader_y_m")
            for ax, t in zip(axes[0], times):
                _draw_world(ax, world)
                n = _draw_cells(ax, cell_table, t)
                if lx is not None and ly is not None:
                    ax.plot(lx, ly, color="#7b3294", lw=1.5, label="leader", zorder=5)
                if rx is not None and ry is not None:
                    ax.plot(rx, ry, color="#2166ac", lw=1.0, alpha=0.6, label="robot", zorder=5)
                lt = log.get("t_s")
                for past in np.arange(t - 10.0, t, 2.0):  # the path's earlier arrow clusters, faint
                    k = _row(log, past)
                    if k is None or lt[k] < 0 or abs(lt[k] - past) > 0.1:
                        continue
                    px, py = log.get("robot_x_m")[k], log.get("robot_y_m")[k]
                    _arrow(ax, px, py, (log.get("a_goal_x")[k], log.get("a_goal_y")[k]), "#1a9850", 0.35, 0.008)
                    _arrow(ax, px, py, (log.get("a_static_x")[k], log.get("a_static_y")[k]), "#d73027", 0.35, 0.008)
                k = _row(log, t)
                px, py = log.get("robot_x_m")[k], log.get("robot_y_m")[k]
                _arrow(ax, px, py, (log.get("a_goal_x")[k], log.get("a_goal_y")[k]), "#1a9850")
                _arrow(ax, px, py, (log.get("a_static_x")[k], log.get("a_static_y")[k]), "#d73027")
                _arrow(ax, px, py, (log.get("a_people_x")[k], log.get("a_people_y")[k]), "#fdae61")
                ax.plot(px, py, "x", color="black", ms=9, mew=2, zorder=8)
                gx, gy = log.get("goal_x_m")[k], log.get("goal_y_m")[k]
                if np.isfinite(gx) and np.isfinite(gy):
                    ax.plot(gx, gy, "*", color="#1a9850", ms=11, zorder=8, label="goal (set point)")
                ax.set_xlim(px - 4.0, px + 4.0)
                ax.set_ylim(py - 3.5, py + 3.5)
                ax.set_aspect("equal")
                ax.set_title(f"t = {t:.1f} s: {n} cells")
                ax.set_xlabel("world x [m]")
                ax.set_ylabel("world y [m]")
            handles = [plt.Line2D([], [], color="#1a9850", lw=3, label="goal pull"),
                       plt.Line2D([], [], color="#d73027", lw=3, label="static obstacles' push"),
                       plt.Line2D([], [], color="#fdae61", lw=3, label="people's push"),
                       Rectangle((0, 0), 1, 1, facecolor=_CELL_COLOURS[0], label="cell, finest"),
                       Rectangle((0, 0), 1, 1, facecolor=_CELL_COLOURS[2], label="cell, 4x coarser")]
            handles += axes[0][0].get_legend_handles_labels()[0]
            axes[0][-1].legend(handles=handles, loc="upper right", fontsize=7, framealpha=0.85)
            fig.suptitle(f"{case} / {variant}, seed {seed}: the planner's cells and accelerations")
            fig.tight_layout()
            name = maker._save(fig, f"navigation_view_{slug(case)}_{slug(variant)}.png")
            figures.append(Figure(
                name, f"{case} / {variant}: the planner's view",
                "As the paper's waverider figure: at three time steps (first seed) the obstacle cells the planner "
                "received (planner_cells.csv; darker = finer, faint = above the base), the leader's (purple) and the "
                "robot's (blue) true paths, the robot (x) and its goal (star), and the goal's pull (green), the "
                f"static obstacles' push (red) and the people's push (orange) as arrows ({ARROW_SCALE_S2} m per "
                f"m/s^2, cut at {ARROW_MAX_M} m; faint: every 2 s before). Drawn in W through the odometry origin.",
                case))
    return figures


def navigation_boxplots(maker):
    """Per case whose variants choose the planner (`pipeline.planner.type`), a box per planner of each navigation
    metric over the seeds (other cases: none)."""
    results = maker.results
    figures = []
    for case in results.case_names:
        variants = results.variants_of(case)
        names = [m for m in NAV_METRICS
                 if any(_values(results, case, v, m) for v in variants)]
        if "obstacle_cells_mean" not in names and "runtime_navigation_cores" not in names:
            continue  # not a navigation experiment
        if not any("pipeline.planner.type" in (results.entry(case, v).params or {}) for v in variants):
            continue  # the variants compare something else (trackers): one robot motion, nothing per planner
        cols = 4
        rows = (len(names) + cols - 1) // cols
        fig, axes = plt.subplots(rows, cols, figsize=(4.0 * cols, 3.0 * rows), squeeze=False)
        for ax, name in zip(axes.flat, names):
            data = [_values(results, case, v, name) for v in variants]
            shown = [(v, d) for v, d in zip(variants, data) if d]
            box = ax.boxplot([d for _, d in shown], patch_artist=True, widths=0.6)
            for patch, (v, _) in zip(box["boxes"], shown):
                patch.set_facecolor(maker.colours[v])
                patch.set_alpha(0.6)
            ax.set_xticks(range(1, len(shown) + 1))
            ax.set_xticklabels([v for v, _ in shown], rotation=20, fontsize=8)
            ax.set_title(name, fontsize=9)
        for ax in list(axes.flat)[len(names):]:
            ax.set_visible(False)
        fig.suptitle(f"{case}: navigation metrics per planner over the seeds")
        fig.tight_layout()
        name = maker._save(fig, f"navigation_metrics_{slug(case)}.png")
        figures.append(Figure(name, f"{case}: navigation metrics per planner",
                              "Box plots over the seeds (summary.json values) of the navigation metrics: collisions, "
                              "clearances, time within 0.45 m of a person, success, distance error, path length, "
                              "jerk, time stuck, map cells per planner call, planner p95 time and navigation cores.",
                              case))
    return figures


def _values(results, case, variant, metric):
    entry = results.entry(case, variant)
    if entry is None:
        return []
    values = (entry.metrics.get(metric) or {}).get("values") or []
    return [float(v) for v in values if isinstance(v, (int, float)) and not isinstance(v, bool) and np.isfinite(v)]


def navigation_figures(maker):
    """Both navigation figures (empty for experiments without planner logs or navigation metrics)."""
    return navigation_views(maker) + navigation_boxplots(maker)
