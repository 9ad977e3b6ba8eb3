#!/usr/bin/env python3
"""scripts/nav_cells_near.py on a hand-made results folder: two seeds per variant, snapshots with and
without a cell within 3 m of the base; the printed row is checked by hand, and a folder without any near
snapshot ends with the script's message.

Usage: test_nav_cells_near.py SOURCE_DIR
"""
import os
import shutil
import subprocess
import sys
import tempfile

SCRIPT = os.path.join(os.path.abspath(sys.argv[1]), 'scripts', 'nav_cells_near.py')


def write_run(root, variant, seed, log_rows, cell_rows):
    d = os.path.join(root, 'runs', 'case_a', variant, str(seed))
    os.makedirs(d)
    with open(os.path.join(d, 'planner_log.csv'), 'w') as f:
        f.write('t_s,robot_x_m,robot_y_m\n' + ''.join(f'{t},{x},{y}\n' for t, x, y in log_rows))
    with open(os.path.join(d, 'planner_cells.csv'), 'w') as f:
        f.write('t_s,x_m,y_m,z_m,size_m\n' + ''.join(f'{t},{x},{y},{z},{s}\n' for t, x, y, z, s in cell_rows))


def main():
    failures = []
    with tempfile.TemporaryDirectory() as root:
        log = [('1.0000', 0.0, 0.0), ('2.0000', 10.0, 0.0)]
        # rmp, seed 1: at 1 s two cells, one 2 m away (near); at 2 s (base at x = 10) one cell 6.4 m away
        # (not near). Seed 2: at 1 s four cells, the nearest 2.9 m away.
        write_run(root, 'rmp', 1, log, [('1.0000', 2.1, 0.0, 0.3, 0.2), ('1.0000', 8.0, 0.0, 0.3, 1.6),
                                       ('2.0000', 3.6, 0.0, 0.4, 0.8)])
        write_run(root, 'rmp', 2, log, [('1.0000', 2.95, 0.0, 0.3, 0.1)] + [('1.0000', 9.0, 0.0, 0.3, 1.6)] * 3)
        # rmp_flat: 12 and 8 leaves within 3 m at 1 s.
        write_run(root, 'rmp_flat', 1, log, [('1.0000', 2.05, 0.0, 0.35, 0.1)] * 12)
        write_run(root, 'rmp_flat', 2, log, [('1.0000', 2.95, 0.0, 0.35, 0.1)] * 8)
        out = subprocess.run([sys.executable, SCRIPT, root, 'case_a'], capture_output=True, text=True)
        want = '| case_a | 3 (2) | 10 (2) | 0.30 |\n'  # (2 + 4) / 2 against (12 + 8) / 2
        if out.returncode != 0 or out.stdout != want:
            failures.append(f'row: exit {out.returncode}, stdout {out.stdout!r}, stderr {out.stderr!r}, want {want!r}')
        # --pair names the two variants: the same folders copied under other names give the same row,
        # and the pair reversed gives the reciprocal ratio.
        shutil.copytree(os.path.join(root, 'runs', 'case_a', 'rmp'), os.path.join(root, 'runs', 'case_a', 'rmp_guard'))
        shutil.copytree(os.path.join(root, 'runs', 'case_a', 'rmp_flat'),
                        os.path.join(root, 'runs', 'case_a', 'rmp_flat_guard'))
        out = subprocess.run([sys.executable, SCRIPT, '--pair', 'rmp_guard,rmp_flat_guard', root, 'case_a'],
                             capture_output=True, text=True)
        if out.returncode != 0 or out.stdout != want:
            failures.append(f'--pair: exit {out.returncode}, stdout {out.stdout!r}, stderr {out.stderr!r}, want {want!r}')
        out = subprocess.run([sys.executable, SCRIPT, '--pair', 'rmp_flat,rmp', root, 'case_a'], capture_output=True,
                             text=True)
        if out.returncode != 0 or out.stdout != '| case_a | 10 (2) | 3 (2) | 3.33 |\n':
            failures.append(f'--pair reversed: exit {out.returncode}, stdout {out.stdout!r}')
        out = subprocess.run([sys.executable, SCRIPT, '--pair', 'rmp', root, 'case_a'], capture_output=True, text=True)
        want_error = "--pair: expected MULTI,FLAT (two variant names), got 'rmp'\n"
        if out.returncode != 1 or out.stderr != want_error:
            failures.append(f'--pair bad: exit {out.returncode}, stderr {out.stderr!r}, want {want_error!r}')
    with tempfile.TemporaryDirectory() as root:
        write_run(root, 'rmp', 1, [('1.0000', 0.0, 0.0)], [('1.0000', 5.0, 0.0, 0.3, 0.1)])
        write_run(root, 'rmp_flat', 1, [('1.0000', 0.0, 0.0)], [('1.0000', 5.0, 0.0, 0.3, 0.1)])
        out = subprocess.run([sys.executable, SCRIPT, root, 'case_a'], capture_output=True, text=True)
        want = os.path.join(root, 'runs', 'case_a', 'rmp') + ': no snapshot with a cell within 3.0 m\n'
        if out.returncode != 1 or out.stderr != want:
            failures.append(f'none near: exit {out.returncode}, stderr {out.stderr!r}, want {want!r}')
    for f in failures:
        print('FAIL', f)
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main())
