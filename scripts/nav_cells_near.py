#!/usr/bin/env python3
"""Obstacle cells per planner snapshot while an obstacle is near, for rmp against rmp_flat.

Usage: scripts/nav_cells_near.py [--pair MULTI,FLAT] RESULTS_DIR CASE [CASE ...]

RESULTS_DIR is the output of `leash run` on a follow spec with `output.write_logs: true` and the
variants `rmp` and `rmp_flat` (or the two named by --pair, e.g. `--pair rmp_guard,rmp_flat_guard`). For each case it reads every seed's `planner_cells.csv` (the cells the
planner received, logged at 1 Hz when there are any) and `planner_log.csv` (the base's position), keeps
the snapshots in which some cell's nearest point lies within RADIUS_M (the flat query's radius) of the
base's ground point, and prints a markdown row: mean cells per kept snapshot of each variant (number of
snapshots) and their ratio. The metric `obstacle_cells_mean` instead averages over every planner call,
so it counts the flat query's empty calls while the multi-resolution query still returns far cells.
Standard library only.
"""
import collections
import csv
import math
import os
import statistics
import sys

RADIUS_M = 3.0


def near_snapshot_sizes(run_dir):
    """Cells per snapshot of one run, for the snapshots with a cell within RADIUS_M of the base."""
    with open(os.path.join(run_dir, 'planner_log.csv')) as f:
        position = {r['t_s']: (float(r['robot_x_m']), float(r['robot_y_m'])) for r in csv.DictReader(f)}
    snapshots = collections.defaultdict(list)
    with open(os.path.join(run_dir, 'planner_cells.csv')) as f:
        for r in csv.DictReader(f):
            snapshots[r['t_s']].append(r)
    sizes = []
    for t, cells in snapshots.items():
        if t not in position:
            continue
        x, y = position[t]

        def distance(c):
            h = 0.5 * float(c['size_m'])
            dx = max(abs(float(c['x_m']) - x) - h, 0.0)
            dy = max(abs(float(c['y_m']) - y) - h, 0.0)
            dz = max(abs(float(c['z_m'])) - h, 0.0)
            return math.sqrt(dx * dx + dy * dy + dz * dz)

        if any(distance(c) < RADIUS_M for c in cells):
            sizes.append(len(cells))
    return sizes


def main(argv):
    pair = ('rmp', 'rmp_flat')
    if len(argv) > 2 and argv[1] == '--pair':
        pair = tuple(argv[2].split(','))
        if len(pair) != 2 or not all(pair):
            sys.exit(f'--pair: expected MULTI,FLAT (two variant names), got {argv[2]!r}')
        argv = argv[:1] + argv[3:]
    if len(argv) < 3:
        sys.exit(__doc__.split('\n\n')[1])
    results = argv[1]
    for case in argv[2:]:
        row = {}
        for variant in pair:
            base = os.path.join(results, 'runs', case, variant)
            sizes = []
            for seed in sorted(os.listdir(base)):
                sizes += near_snapshot_sizes(os.path.join(base, seed))
            if not sizes:
                sys.exit(f'{base}: no snapshot with a cell within {RADIUS_M} m')
            row[variant] = (statistics.mean(sizes), len(sizes))
        (m, n), (mf, nf) = row[pair[0]], row[pair[1]]
        print(f'| {case} | {m:.0f} ({n}) | {mf:.0f} ({nf}) | {m / mf:.2f} |')


if __name__ == '__main__':
    main(sys.argv)
