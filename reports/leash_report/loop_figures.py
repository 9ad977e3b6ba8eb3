"""The closed-loop figure of follow runs (the paper's Results / Leader Following, its top-down views of
the leader's and the robot's paths), beside the report's other figures.

- closed_loop_views: per case whose runs logged the people (people.csv) and the tracker's identity
  (estimates.csv), one panel per variant, first seed, top-down in W: the static world, every other
  person's path (grey, its position at the end as a circle), the leader's path (purple) and the robot's
  (blue), the tracker's estimate at each update coloured by whom it was on (the report's identity codes),
  a large red mark where each stretch on someone else began, and the robot's contacts.

Inputs per run (experiments/include/leash/experiments/observers.h): trajectories.csv, people.csv (t_s, id,
x_m, y_m, radius_m, leader), estimates.csv (est_x_m, est_y_m in W; the identity columns), world.json.
"""

import numpy as np

from .figures import IDENTITY_CODES, Figure, _draw_world, plt, slug
from .results import TRAJECTORIES_CSV, WORLD_JSON

PEOPLE_CSV = "people.csv"
_LEADER_COLOUR = "#7b3294"
_ROBOT_COLOUR = "#2166ac"
_PERSON_COLOUR = "#8c8c8c"


def _first_seed_tables(results, case, variant):
    """(seed, trajectories, people) of the first seed that has both logs with rows, or None."""
    people = dict(results.load_csv(case, variant, PEOPLE_CSV))
    for seed, path in results.load_csv(case, variant, TRAJECTORIES_CSV):
        crowd = people.get(seed)
        if crowd is None or crowd.get("id") is None or not crowd.get("id").size:
            continue
        if path.get("robot_x_m") is None or not path.get("robot_x_m").size:
            continue
        return seed, path, crowd
    return None


def _estimates_of(results, case, variant, seed):
    """The estimate positions in W and identity codes of `seed`'s tracker updates with a position."""
    for s, table in results.load_csv(case, variant, "estimates.csv"):
        if s != seed:
            continue
        cols = [table.get(c) for c in ("t_s", "tracker_ran", "has_position", "est_x_m", "est_y_m", "leader_id", "on_id")]
        if any(c is None for c in cols):
            return None
        t, ran, has, x, y, leader, on = cols
        keep = (ran == 1) & (has == 1) & np.isfinite(x) & np.isfinite(y) & np.isfinite(leader)
        t, x, y, leader, on = t[keep], x[keep], y[keep], leader[keep], on[keep]
        code = np.full(t.size, 2, dtype=int)  # on nobody
        code[np.isfinite(on) & (on == leader)] = 0
        code[np.isfinite(on) & (on != leader)] = 1
        return t, x, y, code
    return None


def _onsets(code):
    """Indices where a run of code 1 (on someone else) begins."""
    wrong = code == 1
    return np.flatnonzero(wrong & ~np.concatenate(([False], wrong[:-1])))


def closed_loop_views(maker):
    """Per case with people.csv and estimates.csv logs: the top-down closed-loop view, one panel per variant."""
    results = maker.results
    figures = []
    for case in results.case_names:
        panels = []
        for variant in results.variants_of(case):
            first = _first_seed_tables(results, case, variant)
            if first is None:
                continue
            seed, path, crowd = first
            panels.append((variant, seed, path, crowd, _estimates_of(results, case, variant, seed)))
        if not panels or all(p[4] is None for p in panels):
            continue
        n = len(panels)
        cols = min(n, 3)
        rows = (n + cols - 1) // cols
        fig, axes = plt.subplots(rows, cols, figsize=(5.6 * cols, 4.9 * rows), squeeze=False)
        bounds = []
        for ax, (variant, seed, path, crowd, est) in zip(axes.flat, panels):
            _draw_world(ax, results.load_json(case, variant, WORLD_JSON) or {})
            ids, px, py = crowd.get("id"), crowd.get("x_m"), crowd.get("y_m")
            lead = crowd.get("leader")
            others = [int(i) for i in np.unique(ids[np.isfinite(ids)])
                      if lead is None or not np.any(lead[ids == i] == 1)]
            for k, person in enumerate(others):
                m = ids == person
                ax.plot(px[m], py[m], "-", color=_PERSON_COLOUR, lw=0.9, alpha=0.7, zorder=3,
                        label="other people" if k == 0 else None)
                ax.plot(px[m][-1], py[m][-1], "o", color=_PERSON_COLOUR, ms=5, zorder=3)
            lx, ly = path.get("leader_x_m"), path.get("leader_y_m")
            rx, ry = path.get("robot_x_m"), path.get("robot_y_m")
            if lx is not None and ly is not None and np.isfinite(lx).any():
                ax.plot(lx, ly, "-", color=_LEADER_COLOUR, lw=2.0, zorder=5, label="leader")
                bounds.append((np.nanmin(lx), np.nanmax(lx), np.nanmin(ly), np.nanmax(ly)))
            ax.plot(rx, ry, "-", color=_ROBOT_COLOUR, lw=1.6, zorder=5, label="robot")
            ax.plot(rx[0], ry[0], "s", color=_ROBOT_COLOUR, ms=6, zorder=6)
            bounds.append((np.nanmin(rx), np.nanmax(rx), np.nanmin(ry), np.nanmax(ry)))
            touching = np.zeros(rx.size, dtype=bool)
            for col in ("clearance_static_m", "clearance_people_m"):
                c = path.get(col)
                if c is not None:
                    touching |= np.nan_to_num(c, nan=1.0) <= 0.0
            if touching.any():
                ax.plot(rx[touching], ry[touching], "x", color="#e7298a", ms=6, mew=1.5, zorder=8, label="robot in contact")
            wrong_share = float("nan")
            if est is not None:
                _, ex, ey, code = est
                for value, (label, colour) in enumerate(IDENTITY_CODES[:3]):
                    m = code == value
                    if m.any():
                        ax.scatter(ex[m], ey[m], s=7, color=colour, alpha=0.6, linewidths=0, zorder=6,
                                   label=f"estimate {label}")
                starts = _onsets(code)
                if starts.size:
                    ax.scatter(ex[starts], ey[starts], s=90, marker="X", color="#d62728", edgecolors="black",
                               linewidths=0.6, zorder=9, label="on someone else from here")
                wrong_share = float(np.mean(code == 1)) if code.size else float("nan")
            share = "" if not np.isfinite(wrong_share) else f", {100 * wrong_share:.0f} % of estimates on someone else"
            ax.set_title(f"{variant} (seed {seed}){share}", fontsize=9)
            ax.set_xlabel("world x [m]")
            ax.set_ylabel("world y [m]")
        for ax in list(axes.flat)[n:]:
            ax.set_visible(False)
        if bounds:
            b = np.array(bounds)
            for ax in list(axes.flat)[:n]:
                ax.set_xlim(np.nanmin(b[:, 0]) - 1.0, np.nanmax(b[:, 1]) + 1.0)
                ax.set_ylim(np.nanmin(b[:, 2]) - 1.0, np.nanmax(b[:, 3]) + 1.0)
                ax.set_aspect("equal", adjustable="datalim")
        handles, labels = {}, []
        for ax in list(axes.flat)[:n]:
            for h, label in zip(*ax.get_legend_handles_labels()):
                if label not in handles:
                    handles[label] = h
                    labels.append(label)
        fig.legend([handles[label] for label in labels], labels, loc="lower center", ncol=min(5, len(labels)),
                   fontsize=8, framealpha=0.9)
        fig.suptitle(f"{case}: the closed loop from above (first seed)")
        fig.tight_layout(rect=(0, 0.07 if rows == 1 else 0.05, 1, 1))
        name = maker._save(fig, f"closed_loop_{slug(case)}.png")
        figures.append(Figure(
            name, f"{case}: the closed loop from above",
            "Top-down in the world frame, one panel per variant (its first seed): the static world (world.json), "
            "the true paths of the leader (purple), the robot (blue, start square) and every other person (grey, "
            "circle at the end; people.csv), the tracker's estimate at each update (estimates.csv) coloured by "
            "whom it was on (green the leader, red someone else, orange nobody within the identity radius), a "
            "red X where each stretch on someone else began, and the robot's contacts (pink x).", case))
    return figures
