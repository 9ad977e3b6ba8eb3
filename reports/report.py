#!/usr/bin/python3
"""leash report: figures + HTML from a results folder.

Usage: /usr/bin/python3 reports/report.py DIR [--out OUT_DIR] [--paper-values FILE]

Reads DIR/summary.json (and, when present, the per-run logs under DIR/runs/), writes
DIR/report/index.html plus PNG figures beside it, and prints the path of index.html as the last
stdout line. Exit 0 on success, 2 on bad input (the message names the file and what is wrong).
"""

import argparse
import atexit
import os
import shutil
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))



def _writable_config_dir():
    """matplotlib needs a writable config/cache folder; use a temporary one (removed at exit) if
    the user's is not writable, e.g. under a sandboxed CI user."""
    path = os.environ.get("MPLCONFIGDIR") or os.path.expanduser("~/.config/matplotlib")
    probe = path
    while not os.path.exists(probe) and os.path.dirname(probe) != probe:
        probe = os.path.dirname(probe)
    if not os.access(probe, os.W_OK):
        os.environ["MPLCONFIGDIR"] = tempfile.mkdtemp(prefix="leash-mpl-")
        atexit.register(shutil.rmtree, os.environ["MPLCONFIGDIR"], True)


_writable_config_dir()

from leash_report import page as html_page  # noqa: E402
from leash_report.figures import FigureMaker  # noqa: E402
from leash_report.loop_figures import closed_loop_views  # noqa: E402
from leash_report.nav_figures import navigation_figures  # noqa: E402
from leash_report.track_figures import track_views  # noqa: E402
from leash_report.results import (AOA_BIAS_CSV, AOA_ESTIMATES_CSV, ESTIMATES_CSV, TRAJECTORIES_CSV,  # noqa: E402
                                  InputError, Results)
from leash_report.tables import (default_paper_values_path, honest_statements, load_paper_values,  # noqa: E402
                                 metric_tables, paper_comparison)


def build_report(results_dir, out_dir=None, paper_values_path=None):
    """Write the report for `results_dir` into `out_dir` (default DIR/report); returns index.html's path.

    Raises InputError on a results folder or paper_values file that cannot be read.
    """
    results = Results.load(results_dir)
    out_dir = os.path.abspath(out_dir or os.path.join(results.root, "report"))
    os.makedirs(out_dir, exist_ok=True)
    for name in os.listdir(out_dir):  # figures of an earlier report must not linger
        if name.endswith(".png"):
            os.remove(os.path.join(out_dir, name))

    paper_values = load_paper_values(paper_values_path or default_paper_values_path())
    tables = metric_tables(results)
    comparison = paper_comparison(results, paper_values)
    statements = honest_statements(results)

    maker = FigureMaker(results, out_dir)
    figures = []
    if results.has_csv(AOA_ESTIMATES_CSV):
        figures += maker.error_histograms()
        figures += maker.error_vs_bearing()
    if results.has_csv(AOA_BIAS_CSV):
        figures += maker.bias_floor()
    if results.has_csv(TRAJECTORIES_CSV):
        figures += maker.follow_paths()
    if results.has_csv(ESTIMATES_CSV):
        figures += closed_loop_views(maker)
        figures += maker.identity_timelines()
        figures += maker.position_errors()
    figures += navigation_figures(maker)
    figures += track_views(maker)
    figures += maker.snr_sweep()
    figures += maker.tracking_sweep()
    figures += maker.elevation_sweep()
    figures += maker.realtime_factor()
    figures += maker.runtime()

    page = html_page.Page(f"leash report: {results.experiment}")
    html_page.header(page, results)
    html_page.banners(page, results)  # after the figures: CSV problems found while drawing show up
    page.mark_toc()
    html_page.statements_section(page, statements)
    html_page.paper_section(page, comparison)
    html_page.metric_tables_section(page, results, tables)
    html_page.figures_section(page, results, figures)
    html_page.glossary(page, results)

    index = os.path.join(out_dir, "index.html")
    tmp = index + ".tmp"
    with open(tmp, "w", encoding="utf-8") as handle:
        handle.write(page.render())
    os.replace(tmp, index)
    return index, figures


def main(argv=None):
    parser = argparse.ArgumentParser(prog="leash report",
                                     description="figures + HTML report from a leash results folder")
    parser.add_argument("dir", help="results folder (holds summary.json)")
    parser.add_argument("--out", help="output folder (default: DIR/report)")
    parser.add_argument("--paper-values", help="paper reference values (default: reports/paper_values.json)")
    args = parser.parse_args(argv)
    try:
        index, figures = build_report(args.dir, args.out, args.paper_values)
    except InputError as err:
        print(f"leash report: {err}", file=sys.stderr)
        return 2
    print(f"wrote {len(figures)} figure(s) to {os.path.dirname(index)}")
    print(index)
    return 0


if __name__ == "__main__":
    sys.exit(main())
