"""Report figures (matplotlib, Agg backend), each saved as a PNG beside index.html.

Every function returns a list of Figure records (file name, title, caption); an empty list means the
data for that figure is absent. Colours are fixed per variant across all figures.
"""

import math
import os
import re
from dataclasses import dataclass

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
from matplotlib.patches import Circle, Patch, Polygon  # noqa: E402
import numpy as np  # noqa: E402

from .metrics import metric_info  # noqa: E402
from .results import AOA_BIAS_CSV, AOA_ESTIMATES_CSV, ESTIMATES_CSV, TRAJECTORIES_CSV, WORLD_JSON  # noqa: E402

# Whom a tracker update's estimate is on (estimates.csv: on_id against leader_id), in code order 0-3.
IDENTITY_CODES = (("on the leader", "#2ca02c"), ("on someone else", "#d62728"), ("on nobody", "#ff7f0e"),
                  ("no position", "#c7c7c7"))
OUTLIER_DEG = 20.0  # |error| above this counts as an outlier (matches aoa_outlier_rate)
DPI = 110
_PALETTE = ("#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
            "#bcbd22", "#17becf")

plt.rcParams.update({
    "font.size": 10, "axes.titlesize": 11, "axes.labelsize": 10, "legend.fontsize": 9,
    "axes.grid": True, "grid.alpha": 0.3, "figure.dpi": DPI,
})


@dataclass
class Figure:
    """A written PNG: `file` relative to the report folder, a title and a caption for the page."""

    file: str
    title: str
    caption: str
    case: str = None  # the case it belongs to, None for experiment-wide figures


def _draw_world(ax, world):
    """Static boxes and cylinders of a world.json (scene_experiment.h worldJson) onto `ax`."""
    for b in world.get("boxes", []):
        cx, cy, cz = b["center_m"]
        hx, hy, hz = b["half_size_m"]
        c, s = math.cos(b["yaw_rad"]), math.sin(b["yaw_rad"])
        corners = [(cx + c * x - s * y, cy + s * x + c * y) for x, y in ((hx, hy), (-hx, hy), (-hx, -hy), (hx, -hy))]
        raised = cz - hz > 0.05
        ax.add_patch(Polygon(corners, closed=True, facecolor="#8c564b", edgecolor="black", linewidth=0.5,
                             alpha=0.25 if raised else 0.75, zorder=1 if raised else 2))
    for cyl in world.get("cylinders", []):
        x, y = cyl["center_m"]
        ax.add_patch(Circle((x, y), max(cyl["radius_m"], 0.04), facecolor="#d08c3c", edgecolor="black",
                            linewidth=0.5, zorder=3))


def slug(text):
    """A file-name-safe version of a case or variant name."""
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", text).strip("_") or "x"


class FigureMaker:
    """Draws the report's figures for one Results object into `out_dir`."""

    def __init__(self, results, out_dir):
        self.results = results
        self.out_dir = out_dir
        self.colours = {v: _PALETTE[i % len(_PALETTE)] for i, v in enumerate(results.variant_names)}

    def _save(self, fig, name):
        path = os.path.join(self.out_dir, name)
        fig.savefig(path, dpi=DPI, bbox_inches="tight")
        plt.close(fig)
        return name

    # -- data access ------------------------------------------------------------------------

    def _errors(self, case, variant):
        """Pooled (true bearing [0, 360), error) over seeds of the scored estimates, or None."""
        tables = self.results.load_csv(case, variant, AOA_ESTIMATES_CSV)
        bearings, errors = [], []
        for _, t in tables:
            err, true = t.get("error_deg"), t.get("true_bearing_deg")
            if err is None or true is None:
                continue
            # Scored rows are those with an error value: the harness scores the filtered bearing
            # whenever the truth is known, whatever the raw estimate's `valid` flag (as the metrics do).
            keep = np.isfinite(err) & np.isfinite(true)
            bearings.append(np.mod(true[keep], 360.0))
            errors.append(err[keep])
        if not errors:
            return None
        return np.concatenate(bearings), np.concatenate(errors)

    # -- per-case AoA figures ---------------------------------------------------------------

    def error_histograms(self):
        figures = []
        for case in self.results.case_names:
            data = {v: self._errors(case, v) for v in self.results.variants_of(case)}
            data = {v: d for v, d in data.items() if d is not None and d[1].size}
            if not data:
                continue
            p95 = max(float(np.percentile(np.abs(d[1]), 95)) for d in data.values())
            zoom = float(min(OUTLIER_DEG, max(2.0, math.ceil(1.5 * p95))))
            fig, (ax_zoom, ax_full) = plt.subplots(1, 2, figsize=(11, 4.2))
            for variant, (_, err) in data.items():
                weights = np.full(err.size, 1.0 / err.size)
                rate = 100.0 * np.mean(np.abs(err) > OUTLIER_DEG)
                label = f"{variant} (n={err.size}, {rate:.1f} % beyond \u00b1{OUTLIER_DEG:.0f}\u00b0)"
                colour = self.colours[variant]
                ax_zoom.hist(np.clip(err, -zoom, zoom), bins=np.linspace(-zoom, zoom, 61),
                             weights=weights, histtype="step", lw=1.8, color=colour, label=label)
                ax_full.hist(err, bins=np.arange(-180.0, 180.1, 5.0), weights=weights,
                             histtype="step", lw=1.8, color=colour, label=label)
            n_max = max(d[1].size for d in data.values())
            for ax in (ax_zoom, ax_full):
                ax.set_yscale("log")
                ax.set_ylim(0.5 / n_max, 1.5)
                ax.set_xlabel("bearing error (filtered \u2212 true) [deg]")
                ax.set_ylabel("fraction of estimates per bin")
            ax_zoom.set_title(f"core, |error| \u2264 {zoom:.0f}\u00b0 (edge bins hold the rest)")
            ax_full.set_title("full circle, 5\u00b0 bins")
            ax_full.set_xlim(-180, 180)
            ax_full.set_xticks(np.arange(-180, 181, 45))
            for sign in (-1, 1):
                ax_full.axvline(sign * OUTLIER_DEG, color="k", ls="--", lw=1)
                ax_full.axvspan(sign * OUTLIER_DEG, sign * 180, color="0.93", lw=0, zorder=0,
                                label=f"outlier region (|error| > {OUTLIER_DEG:.0f}\u00b0)" if sign > 0 else None)
            handles, labels = ax_full.get_legend_handles_labels()
            fig.legend(handles, labels, loc="lower center", ncol=min(3, len(labels)), framealpha=0.9,
                       bbox_to_anchor=(0.5, -0.02))
            fig.suptitle(f"{case}: bearing error distribution, pooled over seeds")
            fig.tight_layout(rect=(0, 0.08 + 0.04 * ((len(labels) - 1) // 3), 1, 1))
            name = self._save(fig, f"aoa_error_hist_{slug(case)}.png")
            figures.append(Figure(name, f"{case}: error histogram",
                                  f"Histogram of the filtered bearing error (every scored estimate, all seeds pooled) "
                                  f"per variant, as a fraction of that variant's estimates, log scale so that "
                                  f"tails show. Left: the core up to \u00b1{zoom:.0f}\u00b0 (values beyond are "
                                  f"piled into the edge bins). Right: the full circle; the shaded region beyond "
                                  f"the dashed lines is |error| > {OUTLIER_DEG:.0f}\u00b0, counted by "
                                  f"aoa_outlier_rate.", case))
        return figures

    def error_vs_bearing(self):
        figures = []
        for case in self.results.case_names:
            data = {v: self._errors(case, v) for v in self.results.variants_of(case)}
            data = {v: d for v, d in data.items() if d is not None and d[1].size}
            if not data:
                continue
            all_bearings = np.concatenate([d[0] for d in data.values()])
            all_errors = np.concatenate([d[1] for d in data.values()])
            distinct = np.unique(np.round(all_bearings, 1))
            if distinct.size <= 24:
                centres = distinct

                def assign(b, centres=centres):
                    return np.argmin(np.abs(np.round(b, 1)[:, None] - centres[None, :]), axis=1)
                width_deg = min(30.0, 0.8 * np.min(np.diff(centres))) if centres.size > 1 else 30.0
                binning = "one box per beacon bearing"
            else:
                edges = np.arange(0.0, 360.1, 15.0)
                centres = 0.5 * (edges[:-1] + edges[1:])

                def assign(b, edges=edges, centres=centres):
                    return np.clip(np.digitize(b, edges) - 1, 0, centres.size - 1)
                width_deg = 13.0
                binning = "15\u00b0 bins of true bearing"
            # Linear near zero, logarithmic beyond: the core and the multipath tails both stay readable.
            linthresh = float(np.clip(_nice(2.0 * np.percentile(np.abs(all_errors), 75)), 1.0, 10.0))
            fig, ax = plt.subplots(figsize=(11, 5.0))
            k = len(data)
            box_w = width_deg / k
            for j, (variant, (bearing, err)) in enumerate(data.items()):
                index = assign(bearing)
                groups, positions = [], []
                for i, c in enumerate(centres):
                    g = err[index == i]
                    if g.size:
                        groups.append(g)
                        positions.append(c + (j - (k - 1) / 2) * box_w)
                colour = self.colours[variant]
                parts = ax.boxplot(groups, positions=positions, widths=box_w * 0.85, whis=(5, 95),
                                   showfliers=True, patch_artist=True, manage_ticks=False,
                                   flierprops={"marker": "o", "markersize": 2.5, "markerfacecolor": colour,
                                               "markeredgecolor": "none", "alpha": 0.6})
                for box in parts["boxes"]:
                    box.set(facecolor=colour, alpha=0.35, edgecolor=colour)
                for key in ("whiskers", "caps", "medians"):
                    for line in parts[key]:
                        line.set(color=colour, lw=1.3)
                ax.plot([], [], color=colour, lw=6, alpha=0.5, label=variant)
            ax.set_yscale("symlog", linthresh=linthresh, linscale=1.0)
            top = float(np.max(np.abs(all_errors)))
            ax.set_ylim(-max(top * 1.3, 2 * linthresh), max(top * 1.3, 2 * linthresh))
            ticks = [t for t in (1, 2, 5, 10, 20, 45, 90, 180) if t <= max(top * 1.3, 2 * linthresh)]
            ticks = [t for t in ticks if t >= linthresh / 2 or t == ticks[-1]]
            ax.set_yticks([-t for t in reversed(ticks)] + [0] + ticks)
            ax.set_yticklabels([f"{-t:g}" for t in reversed(ticks)] + ["0"] + [f"{t:g}" for t in ticks])
            ax.axhline(0, color="k", lw=0.8)
            if top > OUTLIER_DEG:
                for sign in (-1, 1):
                    ax.axhline(sign * OUTLIER_DEG, color="k", ls="--", lw=0.8)
                ax.plot([], [], color="k", ls="--", lw=0.8, label=f"\u00b1{OUTLIER_DEG:.0f}\u00b0 outlier threshold")
            if centres.size > 1:
                ax.set_xlim(-15, 375)
            else:
                ax.set_xlim(centres[0] - 30, centres[0] + 30)
            ax.set_xticks(np.arange(0, 361, 45) if centres.size > 8 else centres)
            ax.set_xlabel("true bearing [deg, counter-clockwise from the robot's +x]")
            ax.set_ylabel(f"bearing error [deg] (linear within \u00b1{linthresh:g}\u00b0, log beyond)")
            ax.set_title(f"{case}: bearing error vs true bearing ({binning})")
            ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=k + 1, framealpha=0.9)
            name = self._save(fig, f"aoa_error_vs_bearing_{slug(case)}.png")
            figures.append(Figure(name, f"{case}: error vs bearing",
                                  f"Signed bearing error against the true bearing, {binning}, all seeds pooled, "
                                  f"one box per variant: box = quartiles, line = median, whiskers = 5th-95th "
                                  f"percentile, dots = single estimates beyond the whiskers. The y axis is "
                                  f"linear within \u00b1{linthresh:g}\u00b0 and logarithmic beyond so that "
                                  f"the core and the outliers (dashed: \u00b1{OUTLIER_DEG:.0f}\u00b0) both "
                                  f"show.", case))
        return figures

    def _bias_curves(self, case):
        """{variant: (bearing grid [0, 360), per-seed errors stacked)} from aoa_bias.csv."""
        curves = {}
        for variant in self.results.variants_of(case):
            tables = self.results.load_csv(case, variant, AOA_BIAS_CSV)
            rows = [(t.get("true_bearing_deg"), t.get("error_deg")) for _, t in tables]
            rows = [(b, e) for b, e in rows if b is not None and e is not None and b.size]
            if not rows:
                continue
            b0, e0 = rows[0]
            order = np.argsort(np.mod(b0, 360.0))
            grid = np.mod(b0, 360.0)[order]
            stack = [e0[order]]
            for b, e in rows[1:]:
                o = np.argsort(np.mod(b, 360.0))
                stack.append(np.interp(grid, np.mod(b, 360.0)[o], e[o], period=360.0))
            curves[variant] = (grid, np.vstack(stack))
        return curves

    def bias_floor(self):
        """One figure per distinct set of bias curves (cases with identical curves share a figure)."""
        groups = []  # [ [case, ...], curves ]
        for case in self.results.case_names:
            curves = self._bias_curves(case)
            if not curves:
                continue
            for group in groups:
                if _same_curves(group[1], curves):
                    group[0].append(case)
                    break
            else:
                groups.append([[case], curves])
        figures = []
        for cases, curves in groups:
            case, repeats = cases[0], cases[1:]
            fig, ax = plt.subplots(figsize=(11, 4.0))
            any_spread = False
            for variant, (grid, stack) in curves.items():
                colour = self.colours[variant]
                mean = np.nanmean(stack, axis=0)
                # The metrics' definitions (aoa_bias_floor_mean_deg / _max_deg): per seed the mean and
                # the max of |noise-free error| over the circle, then the mean and the max over seeds.
                floor_mean = float(np.mean(np.nanmean(np.abs(stack), axis=1)))
                floor_max = float(np.nanmax(np.abs(stack)))
                if grid.size and grid[0] < 1e-9:  # close the circle: 360 deg is 0 deg
                    grid = np.append(grid, 360.0)
                    stack = np.hstack([stack, stack[:, :1]])
                    mean = np.append(mean, mean[0])
                ax.plot(grid, mean, color=colour, lw=1.6, marker="o" if grid.size <= 40 else None, ms=4,
                        label=f"{variant} (bias floor: mean {floor_mean:.2f}\u00b0, max {floor_max:.2f}\u00b0)")
                if stack.shape[0] > 1 and np.nanmax(np.ptp(stack, axis=0)) > 1e-9:
                    any_spread = True
                    ax.fill_between(grid, np.nanmin(stack, axis=0), np.nanmax(stack, axis=0),
                                    color=colour, alpha=0.2, lw=0)
            ax.axhline(0, color="k", lw=0.8)
            ax.set_xlim(0, 360)
            ax.set_xticks(np.arange(0, 361, 45))
            ax.set_xlabel("true bearing [deg, counter-clockwise from the robot's +x]")
            ax.set_ylabel("noise-free bearing error [deg]")
            shown = case if not repeats else f"{case} (same for {', '.join(repeats)})"
            ax.set_title(f"{shown}: bias floor without noise")
            ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=min(3, len(curves)), framealpha=0.9)
            name = self._save(fig, f"aoa_bias_floor_{slug(case)}.png")
            spread = " Shaded: the range over seeds (the per-seed array model differs)." if any_spread else ""
            same = (f" The curves of {', '.join(repeats)} are the same (within 0.001\u00b0) and not drawn again."
                    if repeats else "")
            figures.append(Figure(name, f"{case}: bias floor",
                                  f"Deterministic estimator error with noise switched off, over the full circle "
                                  f"of true bearings (aoa_bias.csv); the line is the signed error averaged over "
                                  f"seeds per variant.{spread} The legend's bias floor is the tables': mean = "
                                  f"aoa_bias_floor_mean_deg (each seed's mean |error| over the circle, averaged "
                                  f"over seeds), max = aoa_bias_floor_max_deg (the largest |error| of any seed). "
                                  f"This is the floor no amount of averaging removes.{same}", case))
        return figures

    def follow_paths(self):
        """Per case, the robot's path of every seed and the leader's (first seed) seen from above, one
        panel per variant, over the static world (world.json); contacts marked."""
        figures = []
        for case in self.results.case_names:
            # Only runs with rows: a recording without truth writes the header alone (nothing to draw).
            variants = [v for v in self.results.variants_of(case)
                        if any(t.get("robot_x_m") is not None and t.get("robot_x_m").size
                               for _, t in self.results.load_csv(case, v, TRAJECTORIES_CSV))]
            if not variants:
                continue
            n = len(variants)
            fig, axes = plt.subplots(1, n, figsize=(min(16.0, 5.2 * n), 5.0), squeeze=False)
            bounds = []
            for ax, variant in zip(axes[0], variants):
                _draw_world(ax, self.results.load_json(case, variant, WORLD_JSON) or {})
                tables = self.results.load_csv(case, variant, TRAJECTORIES_CSV)
                contacts = 0
                for i, (seed, t) in enumerate(tables):
                    x, y = t.get("robot_x_m"), t.get("robot_y_m")
                    if x is None or y is None or not x.size:
                        continue
                    first = i == 0
                    ax.plot(x, y, color=self.colours[variant], lw=1.8 if first else 0.7, alpha=1.0 if first else 0.35,
                            label=f"robot, {len(tables)} seeds (seed {seed} bold)" if first else None, zorder=4)
                    bounds.append((np.nanmin(x), np.nanmax(x), np.nanmin(y), np.nanmax(y)))
                    touching = np.zeros(x.size, dtype=bool)
                    for col in ("clearance_static_m", "clearance_people_m"):
                        c = t.get(col)
                        if c is not None:
                            touching |= np.nan_to_num(c, nan=1.0) <= 0.0
                    if touching.any():
                        contacts += 1
                        ax.plot(x[touching], y[touching], "x", color="#e7298a", ms=5, mew=1.4, zorder=8,
                                label="in contact" if contacts == 1 else None)
                    if first:
                        lx, ly = t.get("leader_x_m"), t.get("leader_y_m")
                        if lx is not None and ly is not None and np.isfinite(lx).any():
                            ax.plot(lx, ly, color="#333333", lw=1.6, ls="--", label="leader (seed " + str(seed) + ")",
                                    zorder=5)
                            ax.plot(lx[np.isfinite(lx)][0], ly[np.isfinite(ly)][0], "o", color="#333333", zorder=6)
                            bounds.append((np.nanmin(lx), np.nanmax(lx), np.nanmin(ly), np.nanmax(ly)))
                        ax.plot(x[0], y[0], "s", color="black", ms=5, zorder=6, label="robot start")
                ax.set_title(f"{variant}: {contacts} of {len(tables)} seeds touch something")
                ax.set_xlabel("world x [m]")
                ax.set_ylabel("world y [m]")
                ax.legend(loc="best", fontsize=8, framealpha=0.85)
            if bounds:
                b = np.array(bounds)
                pad = 1.0
                for ax in axes[0]:
                    ax.set_xlim(np.nanmin(b[:, 0]) - pad, np.nanmax(b[:, 1]) + pad)
                    ax.set_ylim(np.nanmin(b[:, 2]) - pad, np.nanmax(b[:, 3]) + pad)
                    ax.set_aspect("equal", adjustable="datalim")
            fig.suptitle(f"{case}: paths seen from above")
            fig.tight_layout()
            name = self._save(fig, f"follow_paths_{slug(case)}.png")
            figures.append(Figure(name, f"{case}: robot and leader paths",
                                  "True paths in the world frame (trajectories.csv): the robot of every seed (the "
                                  "first bold), the leader of the first seed (dashed), the static world (world.json; "
                                  "raised boxes such as a lintel light), and every step in which the footprint "
                                  "touched an obstacle or a person (x).", case))
        return figures

    # -- per-case tracking figures ----------------------------------------------------------

    def _tracker_updates(self, case, variant):
        """Per seed, the tracker updates of estimates.csv as (seed, t_s, code, error_m): code 0 = on the
        leader, 1 = on someone else, 2 = on nobody, 3 = no position (IDENTITY_CODES); only logs with the
        identity columns (tracker_ran, leader_id, on_id, error_m) count."""
        out = []
        for seed, t in self.results.load_csv(case, variant, ESTIMATES_CSV):
            cols = [t.get(c) for c in ("t_s", "tracker_ran", "has_position", "leader_id", "on_id", "error_m")]
            if any(c is None for c in cols):
                continue
            ts, ran, has, leader, on, err = cols
            keep = (ran == 1) & np.isfinite(leader)
            if not keep.any():
                continue
            ts, has, leader, on, err = ts[keep], has[keep], leader[keep], on[keep], err[keep]
            code = np.full(ts.size, 2, dtype=int)
            code[has != 1] = 3
            code[(has == 1) & np.isfinite(on) & (on == leader)] = 0
            code[(has == 1) & np.isfinite(on) & (on != leader)] = 1
            out.append((seed, ts, code, err))
        return out

    def identity_timelines(self):
        """Per case, which person each variant's estimate is on over time: one band per seed, one block
        of bands per variant, coloured by IDENTITY_CODES."""
        figures = []
        for case in self.results.case_names:
            data = [(v, self._tracker_updates(case, v)) for v in self.results.variants_of(case)]
            data = [(v, runs) for v, runs in data if runs]
            if not data:
                continue
            rows = sum(len(runs) for _, runs in data) + 1.5 * (len(data) - 1)
            fig, ax = plt.subplots(figsize=(11.0, min(14.0, 1.4 + 0.16 * rows)))
            y, ticks, labels, t_max = 0.0, [], [], 0.0
            for variant, runs in data:
                top = y
                for seed, ts, code, _ in runs:
                    period = float(np.median(np.diff(ts))) if ts.size > 1 else 0.1
                    for value, (_, colour) in enumerate(IDENTITY_CODES):
                        spans = [(t0, period) for t0 in ts[code == value]]
                        if spans:
                            ax.broken_barh(spans, (y, 0.85), facecolors=colour, linewidth=0)
                    t_max = max(t_max, float(ts[-1]) + period)
                    y += 1.0
                ticks.append((top + y - 1.0) / 2 + 0.4)
                labels.append(f"{variant}\n({len(runs)} seeds)")
                ax.axhline(y + 0.25, color="black", linewidth=0.6)
                y += 1.5
            ax.set_yticks(ticks)
            ax.set_yticklabels(labels)
            ax.set_ylim(y - 1.5, -0.3)
            ax.set_xlim(0, t_max)
            ax.set_xlabel("time [s]")
            ax.grid(False)
            ax.legend(handles=[Patch(facecolor=c, label=label) for label, c in IDENTITY_CODES], loc="upper left",
                      bbox_to_anchor=(1.01, 1.0), framealpha=0.9)
            ax.set_title(f"{case}: whom the estimate is on, per tracker update")
            name = self._save(fig, f"identity_{slug(case)}.png")
            figures.append(Figure(name, f"{case}: identity timeline",
                                  "Every tracker update (estimates.csv, tracker_ran = 1) of every seed, one band per "
                                  "seed in seed order, grouped by variant: on the leader (the person nearest to the "
                                  "estimate, within the identity radius, is the true leader), on someone else, on "
                                  "nobody (no person within the radius), or no position at all. leader_id_accuracy "
                                  "is the leader's share from the first lock on; a wrong lock is a red stretch of at "
                                  "least 0.5 s.", case))
        return figures

    def position_errors(self):
        """Per case, |estimate - true leader| over time: median over seeds per variant with the
        interquartile band."""
        figures = []
        for case in self.results.case_names:
            data = [(v, self._tracker_updates(case, v)) for v in self.results.variants_of(case)]
            data = [(v, runs) for v, runs in data if any(np.isfinite(err).any() for *_, err in runs)]
            if not data:
                continue
            fig, ax = plt.subplots(figsize=(10.0, 4.2))
            top = 0.0
            for variant, runs in data:
                period = min(float(np.median(np.diff(ts))) for _, ts, _, _ in runs if ts.size > 1) \
                    if any(ts.size > 1 for _, ts, _, _ in runs) else 0.1
                n = max(int(round(ts[-1] / period)) for _, ts, _, _ in runs) + 1
                grid = np.full((len(runs), n), np.nan)
                for i, (_, ts, _, err) in enumerate(runs):
                    grid[i, np.clip(np.round(ts / period).astype(int), 0, n - 1)] = err
                present = np.isfinite(grid).any(axis=0)
                times = np.arange(n)[present] * period
                with np.errstate(all="ignore"):
                    q25, q50, q75 = (np.nanpercentile(grid[:, present], q, axis=0) for q in (25, 50, 75))
                colour = self.colours[variant]
                ax.fill_between(times, q25, q75, color=colour, alpha=0.2, linewidth=0)
                ax.plot(times, q50, color=colour, lw=1.5, label=f"{variant} (median of {len(runs)} seeds)")
                top = max(top, float(np.nanmax(q75)))
            ax.axhline(1.0, color="#333333", ls=":", lw=1.0, label="identity radius (1 m)")
            ax.set_ylim(0, max(1.5, min(top * 1.1, 10.0)))
            ax.set_xlabel("time [s]")
            ax.set_ylabel("|estimate - true leader| [m]")
            ax.set_title(f"{case}: leader position error over time")
            ax.legend(loc="upper left", framealpha=0.9)
            name = self._save(fig, f"position_error_{slug(case)}.png")
            figures.append(Figure(name, f"{case}: position error over time",
                                  "Horizontal distance between the tracker's estimate and the true leader at every "
                                  "tracker update (estimates.csv error_m, world frame): per variant the median over "
                                  "seeds (line) and the 25-75 % band; updates without a position are left out (the "
                                  "identity timeline shows them). leader_pos_rmse_m is the per-run RMS of the same "
                                  "distances from the first lock on.", case))
        return figures

    # -- experiment-wide figures ------------------------------------------------------------

    def tracking_axis(self):
        """(params key, {case: value}) when the cases reporting leader_id_accuracy take at least three
        values of one numeric param (the one with the most cases if several), else None."""
        keys = {}
        for c in self.results.cases:
            if c.stat("leader_id_accuracy") is None:
                continue
            for key, value in c.params.items():
                if isinstance(value, (int, float)) and not isinstance(value, bool):
                    keys.setdefault(key, {}).setdefault(c.case, float(value))
        best = None
        for key, by_case in keys.items():
            if len(set(by_case.values())) >= 3 and (best is None or len(by_case) > len(best[1])):
                best = (key, by_case)
        return best

    def tracking_sweep(self):
        """leader_id_accuracy and aoa_in_gate_rate against the param the cases sweep (tracking_axis):
        mean over seeds per variant with min-max bars."""
        axis = self.tracking_axis()
        if axis is None:
            return []
        key, by_case = axis
        r = self.results
        panels = [("leader_id_accuracy", "leader_id_accuracy [fraction]"),
                  ("aoa_in_gate_rate", "aoa_in_gate_rate [fraction]")]
        panels = [(m, label) for m, label in panels if any(r.entry(c, v) and r.entry(c, v).stat(m) is not None
                                                           for c in by_case for v in r.variants_of(c))]
        fig, axes = plt.subplots(1, len(panels), figsize=(5.6 * len(panels), 4.2), squeeze=False)
        for ax, (metric, label) in zip(axes[0], panels):
            for variant in r.variant_names:
                points = []
                for case, x in by_case.items():
                    e = r.entry(case, variant)
                    if e is None or e.stat(metric) is None:
                        continue
                    points.append((x, e.stat(metric), e.stat(metric, "min"), e.stat(metric, "max")))
                if not points:
                    continue
                points.sort()
                xs, ms, lo, hi = (np.array(col, dtype=float) for col in zip(*points))
                ax.errorbar(xs, ms, yerr=[ms - np.where(np.isfinite(lo), lo, ms), np.where(np.isfinite(hi), hi, ms) - ms],
                            color=self.colours[variant], marker="o", capsize=3, label=variant)
            ax.set_xlabel(key)
            ax.set_ylabel(label)
            ax.set_ylim(0, 1.05)
            ax.legend(loc="lower left", framealpha=0.9)
        fig.suptitle(f"tracking against {key}")
        fig.tight_layout()
        name = self._save(fig, "tracking_sweep.png")
        return [Figure(name, f"tracking against {key}",
                       f"Per variant, the mean over seeds (min-max bars) of leader_id_accuracy and, where the "
                       f"tracker uses the AoA sensor, aoa_in_gate_rate, against {key}, the parameter the cases "
                       f"differ by.")]

    def snr_axis(self):
        """(params key, {case: snr}) when cases differ by a numeric param ending in snr_db, else None."""
        keys = {}
        for c in self.results.cases:
            for key, value in c.params.items():
                if key.endswith("snr_db") and isinstance(value, (int, float)) and not isinstance(value, bool):
                    keys.setdefault(key, {}).setdefault(c.case, float(value))
        best = None
        for key, by_case in keys.items():
            if len(set(by_case.values())) >= 2 and (best is None or len(by_case) > len(best[1])):
                best = (key, by_case)
        return best

    def snr_sweep(self):
        axis = self.snr_axis()
        if axis is None:
            return []
        key, by_case = axis
        r = self.results
        cases = sorted(by_case, key=lambda c: by_case[c])
        fig, (ax, ax_ratio) = plt.subplots(1, 2, figsize=(12, 4.8), gridspec_kw={"width_ratios": [3, 2]})
        bound_by_variant = {}
        thresholds = []
        crb_unit = metric_info("aoa_crb_deg", r.metrics_info).unit
        for variant in r.variant_names:
            xs, rmse, lo, hi, crb, ratio, t_snap, snr_snap = [], [], [], [], [], [], [], []
            for case in cases:
                e = r.entry(case, variant)
                if e is None:
                    continue
                value = e.stat("aoa_rmse_deg")
                if value is None:
                    continue
                xs.append(by_case[case])
                rmse.append(value)
                # min-max over seeds: always positive on the log axis (a t-interval of 3 seeds often is not)
                smin, smax = e.stat("aoa_rmse_deg", "min"), e.stat("aoa_rmse_deg", "max")
                lo.append(max(0.0, value - smin) if smin is not None else 0.0)
                hi.append(max(0.0, smax - value) if smax is not None else 0.0)
                bound = e.stat("aoa_crb_deg")
                if bound is not None and crb_unit.replace(" ", "") in ("deg^2", "deg2"):
                    bound = math.sqrt(bound)
                crb.append(bound)
                ratio.append(e.stat("aoa_rmse_over_crb") if e.stat("aoa_rmse_over_crb") is not None
                             else (value / bound if bound else None))
                t_snap.append(e.stat("aoa_snapshots"))
                snr_snap.append(e.stat("aoa_snapshot_snr_db"))
            if not xs:
                continue
            colour = self.colours[variant]
            ax.errorbar(xs, rmse, yerr=[lo, hi], color=colour, marker="o", lw=1.6, capsize=3,
                        label=f"{variant} RMSE")
            pairs = [(x, q) for x, q in zip(xs, ratio) if q is not None]
            if pairs:
                ax_ratio.plot([p[0] for p in pairs], [p[1] for p in pairs], color=colour, marker="o",
                              lw=1.6, label=variant)
                ok_from = None
                for x, q in sorted(pairs, reverse=True):
                    if q <= 2.0:
                        ok_from = x
                    else:
                        break
                thresholds.append((variant, ok_from, max(p[0] for p in pairs)))
            bound_by_variant[variant] = (xs, crb, t_snap, snr_snap)
        if not bound_by_variant:
            plt.close(fig)
            return []
        # The bound: one black line when all variants share it, else one dashed line per variant.
        curves = list(bound_by_variant.items())
        shared = all(_close(curves[0][1][1], c[1][1]) and curves[0][1][0] == c[1][0] for c in curves[1:])
        annotate_from = curves[:1] if shared else curves
        for variant, (xs, crb, t_snap, snr_snap) in annotate_from:
            pts = [(x, b) for x, b in zip(xs, crb) if b is not None]
            if not pts:
                continue
            colour = "k" if shared else self.colours[variant]
            ax.plot([p[0] for p in pts], [p[1] for p in pts], color=colour, ls="--", lw=1.4,
                    label="\u221aCRB" if shared else f"\u221aCRB ({variant})")
        xs, crb, t_snap, snr_snap = curves[0][1]
        t_values = {t for t in t_snap if t is not None}
        t_common = len(t_values) == 1
        for x, b, t, s in zip(xs, crb, t_snap, snr_snap):
            if b is None:
                continue
            parts = []
            if t is not None and not t_common:
                parts.append(f"T={t:.0f}")
            if s is not None:
                parts.append(f"{s:+.1f} dB")
            if parts:
                ax.annotate("\n".join(parts), (x, b), textcoords="offset points", xytext=(0, -22),
                            ha="center", va="top", fontsize=7, color="0.25")
        ax.set_yscale("log")
        ax.margins(x=0.08)
        ax_ratio.margins(x=0.08)
        ax.set_xlabel(f"{key} [dB]")
        ax.set_ylabel("bearing error [deg]")
        t_text = f", T = {next(iter(t_values)):.0f} snapshots" if t_common else ""
        ax.set_title(f"RMSE and \u221aCRB vs SNR{t_text}\n(labels under the bound: per-snapshot SNR"
                     f"{'' if t_common else ' and snapshot count T'})")
        ax.legend(loc="best", framealpha=0.9)
        bottom = min(v for _, (xs_, crb_, _, _) in curves for v in crb_ if v is not None) \
            if any(v is not None for _, (_, crb_, _, _) in curves for v in crb_) else None
        if bottom:
            ymin, ymax = ax.get_ylim()
            ax.set_ylim(min(ymin, bottom / 3.0), ymax)
        ax_ratio.set_yscale("log")
        ax_ratio.axhline(1.0, color="k", ls="--", lw=1.2, label="RMSE = \u221aCRB")
        ax_ratio.axhline(2.0, color="0.4", ls=":", lw=1.2, label="2 \u00d7 \u221aCRB")
        ax_ratio.set_xlabel(f"{key} [dB]")
        ax_ratio.set_ylabel("RMSE / \u221aCRB [-]")
        ax_ratio.set_title("RMSE relative to the bound (1 = efficient)")
        ax_ratio.legend(loc="best", framealpha=0.9)
        name = self._save(fig, "aoa_snr_sweep.png")
        sentences = []
        for variant, ok_from, top in thresholds:
            if ok_from is None:
                sentences.append(f"{variant} stays above 2\u00d7\u221aCRB even at {top:g} dB")
            else:
                sentences.append(f"{variant} is within 2\u00d7\u221aCRB from {ok_from:g} dB up")
        t_caption = (f"T = {next(iter(t_values)):.0f} effective snapshots per estimate at every point"
                     if t_common else "the effective snapshot count T is written under each point")
        figures = [Figure(name, "RMSE against the Cramer-Rao bound",
                          f"Left: RMSE, mean over seeds (error bars: min to max over seeds), and the square root of the Cramer-Rao "
                          f"bound against {key}, log scale; {t_caption}, and the per-snapshot SNR (after slot "
                          f"averaging and the reference product) is written under each bound point. Right: "
                          f"RMSE / \u221aCRB; where it leaves 1 the estimator enters its threshold region. "
                          + ("; ".join(sentences) + "." if sentences else ""))]
        return figures

    def elevation_axis(self):
        """{case: (elevation_deg, range_m)} when cases place the beacon at two or more elevations above
        the array and no two cases share an elevation and range (else they differ in something else, as
        aoa_paper's open space, wall and interferer do, and a line through them would not be a sweep),
        else None. The heights and the distance (scenario.beacon.height_m, scenario.array.height_m,
        scenario.beacon.distance_m) come from the case's params, else from the spec's scenario section."""
        scenario = self.results.spec.get("scenario") if isinstance(self.results.spec, dict) else None
        scenario = scenario if isinstance(scenario, dict) else {}

        def spec_value(section, key):
            sec = scenario.get(section)
            return sec.get(key) if isinstance(sec, dict) else None

        out = {}
        for c in self.results.cases:
            p = c.params
            hb = p.get("scenario.beacon.height_m", spec_value("beacon", "height_m"))
            ha = p.get("scenario.array.height_m", spec_value("array", "height_m"))
            d = p.get("scenario.beacon.distance_m", spec_value("beacon", "distance_m"))
            if not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in (hb, ha, d)) or d <= 0:
                continue
            out[c.case] = (math.degrees(math.atan2(hb - ha, d)), float(d))
        if len({round(e, 1) for e, _ in out.values()}) < 2:
            return None
        points = [(round(e, 1), d) for e, d in out.values()]
        if len(set(points)) < len(points):
            return None
        return out

    def elevation_sweep(self):
        """Outlier share, median p95 and candidate hit rate against the beacon's elevation, one line per
        variant and range; empty unless the cases sweep the elevation."""
        axis = self.elevation_axis()
        if axis is None:
            return []
        r = self.results
        ranges = sorted({rng for _, rng in axis.values()})
        styles = ["-", "--", ":", "-."]
        panels = [("aoa_outlier_rate", "mean", 100.0, "share of estimates beyond the outlier threshold [%]"),
                  ("aoa_abs_error_p95_deg", "median", 1.0, "p95 of |error|, median over seeds [deg]"),
                  ("aoa_candidate_hit_rate", "mean", 1.0, "candidate hit rate (truth within 10\u00b0) [-]")]
        panels = [pn for pn in panels if pn[0] in r.metric_names()]
        if not panels:
            return []
        fig, axes = plt.subplots(1, len(panels), figsize=(5.2 * len(panels), 4.4), squeeze=False)
        for ax, (metric, stat, scale, label) in zip(axes[0], panels):
            for variant in r.variant_names:
                colour = self.colours[variant]
                for k, rng in enumerate(ranges):
                    pts = []
                    for case, (el, d) in axis.items():
                        if d != rng:
                            continue
                        e = r.entry(case, variant)
                        v = e.stat(metric, stat) if e is not None else None
                        if v is not None:
                            pts.append((el, scale * v))
                    if not pts:
                        continue
                    pts.sort()
                    ax.plot([p[0] for p in pts], [p[1] for p in pts], color=colour, ls=styles[k % len(styles)],
                            marker="o", lw=1.6, label=f"{variant}, {rng:g} m")
            ax.set_xlabel("beacon elevation above the array plane [deg]")
            ax.set_ylabel(label)
            if metric == "aoa_outlier_rate":
                ax.set_yscale("symlog", linthresh=1.0)
                ax.axhline(1.0, color="k", ls=":", lw=1)
        handles, labels = axes[0][0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="lower center", ncol=min(4, len(labels)), framealpha=0.9,
                   bbox_to_anchor=(0.5, -0.02))
        fig.suptitle("bearing error against the beacon's elevation, per estimator and range")
        fig.tight_layout(rect=(0, 0.1 + 0.04 * ((len(labels) - 1) // 4), 1, 1))
        name = self._save(fig, "aoa_elevation_sweep.png")
        return [Figure(name, "error against elevation",
                       "Per variant (colour) and horizontal range (line style): the share of filtered estimates "
                       "beyond the outlier threshold (mean over seeds; symlog axis, dotted line at 1 %), the p95 of "
                       "|error| (median over seeds: one flipped beacon position moves a seed's p95 by tens of "
                       "degrees) and the share of cycles with the truth within 10\u00b0 of any candidate, against "
                       "the beacon's elevation above the array plane, from each case's beacon and array heights and "
                       "distance.")]

    def realtime_factor(self, target=20.0):
        """Bars of the simulator's realtime_factor per case and variant (min-max over seeds as error
        bars), with the `target` line; empty if no case has the metric."""
        r = self.results
        if "realtime_factor" not in r.metric_names():
            return []
        cases = r.case_names
        variants = [v for v in r.variant_names if any(r.entry(c, v) for c in cases)]
        k = len(variants)
        width = 0.8 / max(k, 1)
        fig, ax = plt.subplots(figsize=(max(6.0, min(14.0, 1.5 + 1.1 * len(cases))), 4.2))
        top = target
        below = []
        for j, variant in enumerate(variants):
            colour = self.colours[variant]
            xs, means, lo, hi = [], [], [], []
            for i, case in enumerate(cases):
                e = r.entry(case, variant)
                if e is None or e.stat("realtime_factor") is None:
                    continue
                raw = (e.metrics.get("realtime_factor") or {}).get("values") or []
                vals = [float(v) for v in raw if isinstance(v, (int, float))] or [e.stat("realtime_factor")]
                m = e.stat("realtime_factor", "median")
                xs.append(i + (j - (k - 1) / 2) * width)
                means.append(m)
                lo.append(m - min(vals))
                hi.append(max(vals) - m)
                top = max(top, max(vals))
                if m < target:
                    below.append(f"{case} ({m:.1f}x)")
            if xs:
                ax.bar(xs, means, width * 0.9, color=colour, label=variant, yerr=[lo, hi], capsize=3)
        ax.axhline(target, color="#d62728", linestyle="--", linewidth=1.2, label=f"target {target:g}x real time")
        ax.set_ylim(0, top * 1.25)
        ax.set_xticks(range(len(cases)))
        ax.set_xticklabels(cases, rotation=30 if len(cases) > 4 else 0, ha="right" if len(cases) > 4 else "center")
        ax.set_xlabel("case")
        ax.set_ylabel("simulated s per CPU s")
        ax.set_title("simulator speed: realtime_factor (one core)")
        ax.legend(loc="upper left", framealpha=0.9)
        name = self._save(fig, "realtime_factor.png")
        verdict = ("every case is at or above the target" if not below
                   else "below the target: " + ", ".join(below))
        return [Figure(name, "simulator realtime factor",
                       f"Simulated seconds per CPU second of the whole simulator (physics, people, every sensor), "
                       f"headline over seeds (the registry's median) with min-max over seeds as error bars, on "
                       f"{r.context.get('host', '?')}; dashed: the {target:g}x target. {verdict.capitalize()}.")]

    def runtime(self):
        """One bar figure per component with runtime_<component>_p50_ms metrics."""
        r = self.results
        names = r.metric_names()
        components = [m[len("runtime_"):-len("_p50_ms")] for m in names
                      if m.startswith("runtime_") and m.endswith("_p50_ms")]
        figures = []
        for comp in components:
            p50, p95 = f"runtime_{comp}_p50_ms", f"runtime_{comp}_p95_ms"
            cases = r.case_names
            variants = [v for v in r.variant_names if any(r.entry(c, v) for c in cases)]
            k = len(variants)
            width = 0.8 / max(k, 1)
            fig, ax = plt.subplots(figsize=(max(6.0, min(14.0, 1.2 + 0.9 * len(cases) * max(k, 1) * 0.6)), 4.2))
            values = []
            for j, variant in enumerate(variants):
                colour = self.colours[variant]
                xs, a, b = [], [], []
                for i, case in enumerate(cases):
                    e = r.entry(case, variant)
                    if e is None or e.stat(p50) is None:
                        continue
                    xs.append(i + (j - (k - 1) / 2) * width)
                    a.append(e.stat(p50))
                    b.append(e.stat(p95))
                if not xs:
                    continue
                b_drawn = [q if q is not None else p for p, q in zip(a, b)]
                ax.bar(xs, b_drawn, width * 0.9, color=colour, alpha=0.3, edgecolor=colour, hatch="//")
                ax.bar(xs, a, width * 0.9, color=colour, label=f"{variant}")
                values += [v for v in a + b_drawn if v and v > 0]
            if not values:
                plt.close(fig)
                continue
            if max(values) / min(values) > 30:
                ax.set_yscale("log")
                ax.set_ylim(min(values) / 2, max(values) * 6)
            else:
                ax.set_ylim(0, max(values) * 1.3)
            handles, labels = ax.get_legend_handles_labels()
            handles += [Patch(facecolor="0.45", label="p50 (solid)"),
                        Patch(facecolor="0.85", edgecolor="0.45", hatch="//", label="p95 (hatched)")]
            ax.set_xticks(range(len(cases)))
            ax.set_xticklabels(cases, rotation=30 if len(cases) > 4 else 0, ha="right" if len(cases) > 4 else "center")
            ax.set_xlabel("case")
            ax.set_ylabel(f"CPU time per {comp} call [ms]")
            ax.set_title(f"runtime per {comp} call (mean over seeds of the per-run p50 / p95)")
            ax.legend(handles=handles, loc="upper left", framealpha=0.9, ncol=2)
            name = self._save(fig, f"runtime_{slug(comp)}.png")
            build = r.context.get("build_type", "?")
            figures.append(Figure(name, f"runtime per {comp} call",
                                  f"CPU time per {comp} call for each case and variant: solid bar = median (p50), "
                                  f"hatched bar behind it = 95th percentile, each the mean over seeds of the "
                                  f"per-run value. Measured on {r.context.get('host', '?')} in a {build} build; "
                                  f"runtime is the one result that differs between machines."))
        return figures


def _nice(x):
    """The smallest of 1, 2, 5 x 10^k that is >= x (x > 0)."""
    if x <= 0:
        return 1.0
    exp = math.floor(math.log10(x))
    for m in (1, 2, 5, 10):
        if m * 10 ** exp >= x:
            return float(m * 10 ** exp)
    return float(10 ** (exp + 1))


def _close(a, b, rel=1e-6):
    if len(a) != len(b):
        return False
    for x, y in zip(a, b):
        if x is None or y is None:
            if x is not y:
                return False
        elif abs(x - y) > rel * max(1.0, abs(x)):
            return False
    return True


def _same_curves(a, b):
    if not a or set(a) != set(b):
        return False
    for v in a:
        (ga, sa), (gb, sb) = a[v], b[v]
        # equal within the CSV's print precision (the harness writes about 6 significant digits)
        if ga.shape != gb.shape or not np.allclose(ga, gb) or not np.allclose(
                np.nanmean(sa, axis=0), np.nanmean(sb, axis=0), rtol=1e-4, atol=1e-3, equal_nan=True):
            return False
    return True
