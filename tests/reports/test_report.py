#!/usr/bin/python3
"""Smoke and content tests of reports/report.py on deterministic fixture results folders.

    /usr/bin/python3 tests/reports/test_report.py                   # run
    /usr/bin/python3 tests/reports/test_report.py --update-golden   # rewrite tests/reports/golden/*
    (or LEASH_UPDATE_GOLDEN=1)

Expected values are recomputed here from the fixture's run.json files, independently of the report code.
"""

import html.parser
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
REPORT = os.path.join(SOURCE, "reports", "report.py")
PYTHON = "/usr/bin/python3"
GOLDEN_DIR = os.path.join(HERE, "golden")
UPDATE_GOLDEN = os.environ.get("LEASH_UPDATE_GOLDEN") == "1"

sys.path.insert(0, HERE)
import make_fixture  # noqa: E402

VOID = {"img", "meta", "br", "hr", "link", "input"}


class Node:
    def __init__(self, tag, attrs, parent):
        self.tag, self.attrs, self.parent = tag, dict(attrs), parent
        self.children = []

    def text(self):
        return "".join(c if isinstance(c, str) else c.text() for c in self.children)

    def norm_text(self):
        return re.sub(r"\s+", " ", self.text()).strip()

    def iter(self, tag=None):
        for c in self.children:
            if isinstance(c, Node):
                if tag is None or c.tag == tag:
                    yield c
                yield from c.iter(tag)

    def has_class(self, name):
        return name in self.attrs.get("class", "").split()


class TreeBuilder(html.parser.HTMLParser):
    """A minimal DOM of the report (which is well-formed HTML written by report.py)."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.root = Node("#root", {}, None)
        self.cur = self.root

    def handle_starttag(self, tag, attrs):
        node = Node(tag, attrs, self.cur)
        self.cur.children.append(node)
        if tag not in VOID:
            self.cur = node

    def handle_endtag(self, tag):
        node = self.cur
        while node is not self.root and node.tag != tag:
            node = node.parent
        if node is not self.root:
            self.cur = node.parent

    def handle_data(self, data):
        self.cur.children.append(data)


def parse_html(path):
    builder = TreeBuilder()
    with open(path, encoding="utf-8") as handle:
        builder.feed(handle.read())
    return builder.root


def run_report(results_dir, *extra):
    return subprocess.run([PYTHON, REPORT, results_dir, *extra], capture_output=True, text=True, timeout=240)


def per_seed_metric(root, case, variant, metric):
    """Per-seed values of `metric` from the fixture's run.json files (successful runs only)."""
    values = []
    for seed in make_fixture.SEEDS:
        with open(os.path.join(root, "runs", case, variant, str(seed), "run.json")) as handle:
            run = json.load(handle)
        if run["status"] == "ok":
            values.append(run["metrics"][metric])
    return values


def mean(values):
    return sum(values) / len(values)


def first_number(text):
    match = re.search(r"[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?", text)
    return float(match.group(0)) if match else None


def metric_tables_extract(doc):
    """Normalised text of every metric table: one line per row, cells joined by ' | ', the cells
    marked best wrapped in *...*."""
    lines = []
    for table in doc.iter("table"):
        if not table.has_class("metrics"):
            continue
        lines.append(f"## case {table.attrs.get('data-case')}")
        for row in table.iter("tr"):
            cells = []
            for cell in row.children:
                if isinstance(cell, Node) and cell.tag in ("td", "th"):
                    text = cell.norm_text()
                    cells.append(f"*{text}*" if cell.has_class("best") else text)
            lines.append(" | ".join(cells))
    return "\n".join(lines) + "\n"


class AoaPaperReport(unittest.TestCase):
    """Two cases x two variants x three seeds with per-run CSVs and one failed run."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="leash-report-test-")
        cls.root = make_fixture.make_aoa_paper(os.path.join(cls.tmp, "aoa_paper"))
        cls.proc = run_report(cls.root)
        cls.index = os.path.join(cls.root, "report", "index.html")
        cls.doc = parse_html(cls.index) if os.path.isfile(cls.index) else None

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def setUp(self):
        self.assertEqual(self.proc.returncode, 0, f"report.py failed:\n{self.proc.stdout}\n{self.proc.stderr}")
        self.assertIsNotNone(self.doc, "index.html was not written")

    def by_id(self, ident):
        return next((n for n in self.doc.iter() if n.attrs.get("id") == ident), None)

    def test_prints_index_path_last(self):
        self.assertEqual(self.proc.stdout.strip().splitlines()[-1], self.index)
        self.assertEqual(self.proc.stderr.strip(), "")

    def test_every_image_is_a_nonempty_png(self):
        images = [img.attrs["src"] for img in self.doc.iter("img")]
        # per case: histogram, error vs bearing, bias floor; plus the runtime bars
        self.assertEqual(len(images), 7, images)
        for src in images:
            path = os.path.join(self.root, "report", src)
            self.assertTrue(os.path.isfile(path), src)
            with open(path, "rb") as handle:
                head = handle.read(8)
            self.assertEqual(head, b"\x89PNG\r\n\x1a\n", src)
            self.assertGreater(os.path.getsize(path), 5000, src)
        for figure in self.doc.iter("figure"):
            self.assertTrue(any(c.tag == "figcaption" and len(c.norm_text()) > 40 for c in figure.iter()),
                            "every figure has a caption")

    def test_context_and_no_build_warning_for_release(self):
        text = self.doc.norm_text()
        self.assertIn(make_fixture.context("Release")["git_sha"], text)
        self.assertIn("fixture-host", text)
        self.assertIn("Fixture: paper AoA conditions", text)
        self.assertIsNone(self.by_id("warn-build"))
        self.assertIsNone(self.by_id("warn-sanitizers"))

    def test_run_warnings_are_listed_per_message_with_their_seeds(self):
        banner = self.by_id("run-warnings")
        self.assertIsNotNone(banner, "no run-warnings banner")
        rows = [[c.norm_text() for c in r.iter("td")] for r in banner.iter("tr")]
        rows = [r for r in rows if r]
        self.assertEqual(rows, [["wall", "plain_music", "1-2", "40 of 300 estimates were not scored"],
                                ["wall", "plain_music", "3", "the recording skips cycles"]])

    def test_failed_run_is_listed_with_its_error(self):
        banner = self.by_id("failed-runs")
        self.assertIsNotNone(banner)
        rows = [[c.norm_text() for c in r.iter("td")] for r in banner.iter("tr")]
        rows = [r for r in rows if r]
        case, variant, seed = make_fixture.FAILED
        self.assertEqual(rows, [[case, variant, str(seed), make_fixture.FAILED_ERROR]])

    def test_paper_table_has_paper_and_harness_numbers(self):
        table = self.by_id("paper-table")
        self.assertIsNotNone(table)
        expected_paper = {("open_space", "aoa_error_mean_deg"): 3, ("open_space", "aoa_error_std_deg"): 11,
                          ("elevated", "aoa_error_mean_deg"): 4, ("elevated", "aoa_error_std_deg"): 14,
                          ("wall", "aoa_error_mean_deg"): 7, ("wall", "aoa_error_std_deg"): 27}
        seen = set()
        for row in table.iter("tr"):
            key = (row.attrs.get("data-case"), row.attrs.get("data-metric"))
            if key not in expected_paper:
                continue
            seen.add(key)
            cells = {c.attrs.get("class", ""): c for c in row.iter("td")}
            paper_cell = next(c for k, c in cells.items() if "paper-value" in k)
            harness_cell = next(c for k, c in cells.items() if "harness-value" in k)
            self.assertEqual(paper_cell.norm_text(), f"{expected_paper[key]} deg")
            case, metric = key
            if case == "elevated":  # the fixture has no elevated case
                self.assertEqual(harness_cell.norm_text(), "\u2014")
                continue
            harness = mean(per_seed_metric(self.root, case, "paper", metric))
            shown = first_number(harness_cell.norm_text())
            self.assertAlmostEqual(shown, harness, delta=0.006 * abs(harness) + 1e-9,
                                   msg=f"{key}: shown {shown}, expected {harness}")
            # paper_values.json's `beside` variants present in the results get a column each
            beside = {c.attrs.get("data-variant"): c for c in row.iter("td") if c.attrs.get("data-variant")}
            self.assertEqual(set(beside), {"plain_music"})
            if case == "open_space":
                plain = mean(per_seed_metric(self.root, case, "plain_music", metric))
                self.assertAlmostEqual(first_number(beside["plain_music"].norm_text()), plain,
                                       delta=0.006 * abs(plain) + 1e-9)
            row_text = row.norm_text()
            if metric == "aoa_error_std_deg":
                ratio = harness / expected_paper[key]
                self.assertIn(f"{ratio:.2f}", row_text)
                self.assertIn("yes" if 0.5 <= ratio <= 2 else "no", row_text)
        self.assertEqual(seen, set(expected_paper))
        self.assertIn("No harness results for paper case(s) elevated", self.doc.norm_text())

    def test_honest_statements_pick_the_winner(self):
        statements = {(li.attrs["data-case"], li.attrs["data-metric"]): li
                      for li in self.doc.iter("li") if li.has_class("statement")}
        for case in ("open_space", "wall"):
            for metric in ("aoa_abs_error_p95_deg", "aoa_outlier_rate"):
                values = {v: mean(per_seed_metric(self.root, case, v, metric)) for v in ("paper", "plain_music")}
                winner = min(values, key=values.get)
                loser = max(values, key=values.get)
                li = statements[(case, metric)]
                self.assertEqual(li.attrs["data-winner"], winner, li.norm_text())
                self.assertTrue(li.norm_text().startswith(f"{winner} beats {loser} on {case}:"), li.norm_text())
        p95 = statements[("open_space", "aoa_abs_error_p95_deg")].norm_text()
        self.assertRegex(p95, r"^plain_music beats paper on open_space: p95 absolute error 0\.\d+ vs 2\.\d+ deg")

    def test_better_variant_is_bold(self):
        table = next(t for t in self.doc.iter("table") if t.has_class("metrics")
                     and t.attrs.get("data-case") == "open_space")
        rows = {r.children[0].norm_text(): r for r in table.iter("tr")
                if r.children and isinstance(r.children[0], Node) and r.children[0].tag == "td"}
        cells = [c for c in rows["aoa_abs_error_p95_deg"].iter("td")][3:]
        self.assertEqual([c.has_class("best") for c in cells], [False, True])  # paper, plain_music
        self.assertTrue(any(n.tag == "b" for n in cells[1].iter()))
        cells = [c for c in rows["aoa_error_mean_deg"].iter("td")][3:]  # no direction: nothing bold
        self.assertEqual([c.has_class("best") for c in cells], [False, False])
        self.assertEqual(rows["aoa_abs_error_p95_deg"].iter("td").__next__().norm_text(), "aoa_abs_error_p95_deg")

    def test_unknown_metric_is_in_the_table(self):
        self.assertIn("beacon_clock_drift_ppm", metric_tables_extract(self.doc))

    def test_metric_tables_match_golden(self):
        extract = metric_tables_extract(self.doc)
        golden = os.path.join(GOLDEN_DIR, "aoa_paper_metric_tables.txt")
        if UPDATE_GOLDEN:
            os.makedirs(GOLDEN_DIR, exist_ok=True)
            with open(golden, "w", encoding="utf-8") as handle:
                handle.write(extract)
            self.skipTest(f"golden file rewritten: {golden}")
        self.assertTrue(os.path.isfile(golden), f"{golden} missing; run with --update-golden")
        with open(golden, encoding="utf-8") as handle:
            self.assertEqual(extract, handle.read(),
                             "metric tables changed; if intended, rerun with --update-golden and review the diff")


class SnrSweepReport(unittest.TestCase):
    """A summary-only SNR sweep from a Debug build with sanitizers and one shard."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="leash-report-test-")
        cls.root = make_fixture.make_aoa_crb(os.path.join(cls.tmp, "aoa_crb"))
        cls.proc = run_report(cls.root)
        cls.index = os.path.join(cls.root, "report", "index.html")
        cls.doc = parse_html(cls.index) if os.path.isfile(cls.index) else None

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_sweep_figure_and_banners(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        self.assertEqual(self.proc.stdout.strip().splitlines()[-1], self.index)
        images = sorted(img.attrs["src"] for img in self.doc.iter("img"))
        self.assertEqual(images, ["aoa_snr_sweep.png", "runtime_aoa.png"])
        for src in images:
            with open(os.path.join(self.root, "report", src), "rb") as handle:
                self.assertEqual(handle.read(8), b"\x89PNG\r\n\x1a\n")
        text = self.doc.norm_text()
        self.assertIn("Not a Release build", text)
        self.assertTrue(any(n.attrs.get("id") == "warn-sanitizers" for n in self.doc.iter()))
        self.assertIn("built with the sanitizers address,undefined", text)
        self.assertIn("shard 1/2", text)
        self.assertNotIn("failed run", text)
        # plain MUSIC follows the bound from 0 dB up in the fixture, the paper variant never does
        self.assertIn("plain_music is within 2\u00d7\u221aCRB from 0 dB up", text)
        self.assertIn("paper stays above 2\u00d7\u221aCRB even at 20 dB", text)
        self.assertIn("T = 100 effective snapshots", text)


class ElevationSweepReport(unittest.TestCase):
    """Cases that move the beacon's height (array height from the spec): one elevation figure; a plain
    sweep without heights draws none (SnrSweepReport's images)."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="leash-report-elev-")
        cls.root = os.path.join(cls.tmp, "elev")
        os.makedirs(cls.root)
        cases = []
        for height, name in ((0.7, "e0_r1.2"), (0.9116, "e10_r1.2")):
            for variant, outliers in (("paper", [0.3, 0.4]), ("azel_music", [0.0, 0.0])):
                cases.append({"case": name, "variant": variant, "seeds": 2, "seed_values": [1, 2],
                              "params": {"scenario.beacon.distance_m": 1.2, "scenario.beacon.height_m": height},
                              "metrics": {"aoa_outlier_rate": stats(outliers),
                                          "aoa_abs_error_p95_deg": stats([170.0, 160.0] if variant == "paper"
                                                                         else [5.0, 6.0]),
                                          "aoa_candidate_hit_rate": stats([0.5, 0.6] if variant == "paper"
                                                                          else [1.0, 1.0])}})
        make_fixture.write_summary(cls.root, {"schema_version": 1, "experiment": "aoa_elevation_fixture",
                                              "spec": {"scenario": {"array": {"height_m": 0.7}}},
                                              "context": make_fixture.context("Release"), "cases": cases})
        cls.proc = run_report(cls.root)
        cls.index = os.path.join(cls.root, "report", "index.html")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_one_elevation_figure(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        doc = parse_html(self.index)
        images = sorted(img.attrs["src"] for img in doc.iter("img"))
        self.assertEqual(images, ["aoa_elevation_sweep.png"])
        with open(os.path.join(self.root, "report", "aoa_elevation_sweep.png"), "rb") as handle:
            self.assertEqual(handle.read(8), b"\x89PNG\r\n\x1a\n")
        self.assertIn("against the beacon's elevation above the array plane", doc.norm_text())


class ConditionsAtOneElevationReport(unittest.TestCase):
    """Cases that differ in something besides the beacon's place (aoa_paper: open space, a wall, both at
    0 deg and 2.5 m, and one raised beacon) are no elevation sweep: no elevation figure."""

    def test_no_elevation_figure(self):
        tmp = tempfile.mkdtemp(prefix="leash-report-cond-")
        try:
            root = os.path.join(tmp, "cond")
            os.makedirs(root)
            cases = []
            for name, height in (("open_space", 0.7), ("wall", 0.7), ("elevated", 1.1)):
                cases.append({"case": name, "variant": "paper", "seeds": 2, "seed_values": [1, 2],
                              "params": {"scenario.beacon.distance_m": 2.5, "scenario.beacon.height_m": height},
                              "metrics": {"aoa_outlier_rate": stats([0.01, 0.02]),
                                          "aoa_abs_error_p95_deg": stats([20.0, 25.0])}})
            make_fixture.write_summary(root, {"schema_version": 1, "experiment": "aoa_conditions_fixture",
                                              "spec": {"scenario": {"array": {"height_m": 0.7}}},
                                              "context": make_fixture.context("Release"), "cases": cases})
            proc = run_report(root)
            self.assertEqual(proc.returncode, 0, proc.stderr)
            self.assertFalse(os.path.exists(os.path.join(root, "report", "aoa_elevation_sweep.png")))
            images = [img.attrs["src"] for img in parse_html(os.path.join(root, "report", "index.html")).iter("img")]
            self.assertNotIn("aoa_elevation_sweep.png", images)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


def stats(values):
    return make_fixture.aggregate(values)


class FollowPaths(unittest.TestCase):
    """A follow experiment's logs: one path figure per case, a panel per variant, contacts counted from
    the clearance columns of trajectories.csv, the world drawn from world.json."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="leash-report-follow-")
        cls.root = os.path.join(cls.tmp, "follow")
        os.makedirs(cls.root)
        cases = [{"case": "corner", "variant": v, "params": {}, "seeds": 2, "seed_values": [1, 2],
                  "metrics": {"collisions_static": stats([0.0, 0.0] if v == "careful" else [1.0, 0.0])}}
                 for v in ("careful", "straight")]
        with open(os.path.join(cls.root, "summary.json"), "w") as handle:
            json.dump({"schema_version": 1, "experiment": "follow_fixture", "spec": {},
                       "context": make_fixture.context("Release"), "cases": cases}, handle)
        world = {"ground": True, "cylinders": [],
                 "boxes": [{"id": 1, "class": "obstacle", "center_m": [3, 0, 1], "half_size_m": [0.5, 0.5, 1],
                            "yaw_rad": 0}]}
        for variant in ("careful", "straight"):
            for seed in (1, 2):
                run_dir = os.path.join(cls.root, "runs", "corner", variant, str(seed))
                os.makedirs(run_dir)
                with open(os.path.join(run_dir, "world.json"), "w") as handle:
                    json.dump(world, handle)
                with open(os.path.join(run_dir, "trajectories.csv"), "w") as handle:
                    handle.write("t_s,robot_x_m,robot_y_m,robot_yaw_rad,leader_x_m,leader_y_m,clearance_static_m,"
                                 "clearance_people_m\n")
                    for i in range(50):
                        x = 0.1 * i
                        touching = variant == "straight" and seed == 1 and 24 <= i <= 26
                        handle.write(f"{0.1 * i:.1f},{x:.2f},{0.05 * seed:.2f},0,{x + 1.5:.2f},0,"
                                     f"{0.0 if touching else 0.5},nan\n")
        cls.proc = run_report(cls.root)
        cls.index = os.path.join(cls.root, "report", "index.html")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_one_path_figure_per_case(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        png = os.path.join(self.root, "report", "follow_paths_corner.png")
        self.assertTrue(os.path.isfile(png) and os.path.getsize(png) > 5000)
        with open(self.index, encoding="utf-8") as handle:
            html = handle.read()
        self.assertIn("corner: robot and leader paths", html)

    def test_contacts_are_counted_per_variant(self):
        sys.path.insert(0, os.path.join(SOURCE, "reports"))
        from leash_report.figures import FigureMaker
        from leash_report.results import Results
        import matplotlib.pyplot as plt
        titles = []
        original = plt.Figure.savefig

        def keep_titles(fig, *args, **kwargs):
            titles.extend(ax.get_title() for ax in fig.axes)
            return original(fig, *args, **kwargs)
        plt.Figure.savefig = keep_titles
        try:
            FigureMaker(Results.load(self.root), tempfile.mkdtemp(dir=self.tmp)).follow_paths()
        finally:
            plt.Figure.savefig = original
        self.assertEqual(titles, ["careful: 0 of 2 seeds touch something", "straight: 1 of 2 seeds touch something"])


ESTIMATES_HEADER = ("t_s,state,has_position,est_x_m,est_y_m,est_vx_mps,est_vy_mps,true_x_m,true_y_m,goal_valid,"
                    "goal_x_m,goal_y_m,cmd_vx_mps,cmd_vy_mps,cmd_yaw_rate_radps,tracker_ran,leader_id,on_id,error_m\n")


class TrackingFigures(unittest.TestCase):
    """A tracking experiment's estimates.csv: per case an identity timeline and a position-error figure,
    whom each tracker update is on read from on_id against leader_id, and the tracking metrics first
    in the table. A log without the identity columns (an older run) draws neither figure."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="leash-report-tracking-")
        cls.root = os.path.join(cls.tmp, "tracking")
        os.makedirs(cls.root)
        cases = [{"case": c, "variant": v, "params": {}, "seeds": 2, "seed_values": [1, 2],
                  "metrics": {"leader_id_accuracy": stats([1.0, 1.0] if v == "good" else [0.8, 0.9]),
                              "aoa_in_gate_rate": stats([0.9, 0.95]),
                              "collisions_static": stats([0.0, 0.0])}}
                 for c in ("selection", "old_log") for v in ("good", "bad")]
        with open(os.path.join(cls.root, "summary.json"), "w") as handle:
            json.dump({"schema_version": 1, "experiment": "tracking_fixture", "spec": {},
                       "context": make_fixture.context("Release"), "cases": cases,
                       "metrics_info": {"leader_id_accuracy": {"unit": "fraction", "better": "higher",
                                                               "aggregation": "mean", "runtime": False,
                                                               "description": "share of updates on the leader"}}},
                      handle)
        for case in ("selection", "old_log"):
            for variant in ("good", "bad"):
                for seed in (1, 2):
                    run_dir = os.path.join(cls.root, "runs", case, variant, str(seed))
                    os.makedirs(run_dir)
                    with open(os.path.join(run_dir, "estimates.csv"), "w") as handle:
                        if case == "old_log":  # the columns before the identity ones
                            handle.write(ESTIMATES_HEADER.split(",tracker_ran")[0] + "\n")
                            handle.write("0.02,locked,1,1,0,0,0,1,0,1,0,0,0,0,0\n")
                            continue
                        handle.write(ESTIMATES_HEADER)
                        for i in range(200):  # 50 Hz rows, the tracker every fifth: 40 updates
                            ran = int(i % 5 == 0)
                            k = i // 5
                            has = int(not (variant == "bad" and seed == 2 and k < 5))
                            on = 2 if variant == "bad" and seed == 1 and 10 <= k < 20 else 1
                            err = 2.0 if on == 2 else 0.1 + 0.01 * seed
                            handle.write(f"{0.02 * i:.2f},locked,{has},1,0,0,0,1,0,1,0,0,0,0,0,{ran},1,"
                                         f"{on if has else ''},{err if has else ''}\n")
        cls.proc = run_report(cls.root)
        cls.index = os.path.join(cls.root, "report", "index.html")
        cls.doc = parse_html(cls.index) if os.path.isfile(cls.index) else None

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_identity_and_error_figures_per_case_with_identity_columns(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        images = sorted(img.attrs["src"] for img in self.doc.iter("img"))
        self.assertEqual(images, ["identity_selection.png", "position_error_selection.png"])
        for name in images:
            png = os.path.join(self.root, "report", name)
            self.assertGreater(os.path.getsize(png), 5000, name)

    def test_whom_each_update_is_on(self):
        sys.path.insert(0, os.path.join(SOURCE, "reports"))
        from leash_report.figures import FigureMaker
        from leash_report.results import Results
        maker = FigureMaker(Results.load(self.root), tempfile.mkdtemp(dir=self.tmp))
        counts = {}
        for variant in ("good", "bad"):
            for seed, ts, code, err in maker._tracker_updates("selection", variant):
                counts[(variant, int(seed))] = [int((code == c).sum()) for c in range(4)]
                self.assertEqual(ts.size, 40)
        self.assertEqual(counts, {("good", 1): [40, 0, 0, 0], ("good", 2): [40, 0, 0, 0],
                                  ("bad", 1): [30, 10, 0, 0], ("bad", 2): [35, 0, 0, 5]})
        self.assertEqual(maker._tracker_updates("old_log", "good"), [])

    def test_statements_compare_identity_accuracy(self):
        statements = {(li.attrs["data-case"], li.attrs["data-metric"]): li.norm_text()
                      for li in self.doc.iter("li") if li.has_class("statement")}
        self.assertTrue(statements[("selection", "leader_id_accuracy")].startswith(
            "good beats bad on selection: identity accuracy 1 vs 0.850"), statements)

    def test_sweep_figure_needs_three_values_of_one_param(self):
        sys.path.insert(0, os.path.join(SOURCE, "reports"))
        from leash_report.figures import FigureMaker
        from leash_report.results import Results
        root = tempfile.mkdtemp(dir=self.tmp)
        for values, figures in (([-25, -15, 0], 1), ([-25, 0], 0)):
            cases = [{"case": f"diffuse_{v}db", "variant": "beacon_only", "params": {"scene.power_db": v},
                      "seeds": 2, "seed_values": [1, 2],
                      "metrics": {"leader_id_accuracy": stats([0.9 + v / 100, 0.95 + v / 100])}} for v in values]
            with open(os.path.join(root, "summary.json"), "w") as handle:
                json.dump({"schema_version": 1, "experiment": "sweep", "spec": {},
                           "context": make_fixture.context("Release"), "cases": cases}, handle)
            made = FigureMaker(Results.load(root), root).tracking_sweep()
            self.assertEqual(len(made), figures, values)
            if made:
                self.assertEqual(made[0].title, "tracking against scene.power_db")
                self.assertGreater(os.path.getsize(os.path.join(root, made[0].file)), 5000)

    def test_tracking_metrics_lead_the_table(self):
        lines = metric_tables_extract(self.doc).split("## case old_log")[0].splitlines()
        order = [line.split(" | ")[0].split()[0] for line in lines if " | " in line]
        self.assertLess(order.index("leader_id_accuracy"), order.index("aoa_in_gate_rate"))
        self.assertLess(order.index("aoa_in_gate_rate"), order.index("collisions_static"))


class SparseResults(unittest.TestCase):
    """Three variants, a single-variant case, null statistics, no metrics_info, an experiment without
    paper values, and a moving beacon (continuous true bearings) in the CSVs."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="leash-report-test-")
        cls.root = os.path.join(cls.tmp, "sparse")
        os.makedirs(cls.root)
        p95 = {"a": [3.0, 3.2], "b": [1.0, 1.1], "c": [2.0, 2.1]}
        cases = [{"case": "moving", "variant": v, "params": {"scenario.path": ["circle", 2.0]}, "seeds": 2,
                  "seed_values": [5, 6],
                  "metrics": {"aoa_abs_error_p95_deg": stats(p95[v]),
                              "aoa_outlier_rate": (stats([None, None]) if v == "c" else
                                                   stats([0.01, 0.02] if v == "a" else [0.03, 0.04])),
                              "leader_pos_rmse_m": stats([0.2, 0.3])}} for v in ("a", "b", "c")]
        cases.append({"case": "solo", "variant": "a", "params": {}, "seeds": 1, "seed_values": [5],
                      "metrics": {"aoa_abs_error_p95_deg": stats([4.0])}})
        with open(os.path.join(cls.root, "summary.json"), "w") as handle:
            json.dump({"schema_version": 1, "experiment": "no_paper_values", "spec": {},
                       "context": make_fixture.context("Release"), "cases": cases}, handle)
        for variant in ("a", "b"):
            for seed in (5, 6):
                run_dir = os.path.join(cls.root, "runs", "moving", variant, str(seed))
                os.makedirs(run_dir)
                with open(os.path.join(run_dir, "aoa_estimates.csv"), "w") as handle:
                    handle.write("t_s,true_bearing_deg,estimate_deg,filtered_deg,error_deg,valid,runtime_ms\n")
                    for i in range(300):
                        true = (1.2 * i) % 360.0 - 180.0
                        err = (1.0 if variant == "a" else 0.3) * math.sin(0.7 * i + seed)
                        handle.write(f"{0.2 * i:.1f},{true:.2f},{true + err:.3f},{true + err:.3f},{err:.4f},1,\n")
        cls.proc = run_report(cls.root)
        cls.index = os.path.join(cls.root, "report", "index.html")
        cls.doc = parse_html(cls.index) if os.path.isfile(cls.index) else None

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_renders_and_says_what_it_can(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        statements = {(li.attrs["data-case"], li.attrs["data-metric"]): li.norm_text()
                      for li in self.doc.iter("li") if li.has_class("statement")}
        self.assertTrue(statements[("moving", "aoa_abs_error_p95_deg")].startswith(
            "b is best on moving: p95 absolute error 1.05 deg, vs c 2.05, a 3.10 deg"))
        self.assertIn("No value for c.", statements[("moving", "aoa_outlier_rate")])
        self.assertTrue(statements[("moving", "aoa_outlier_rate")].startswith("a beats b on moving"))
        self.assertEqual(statements[("solo", "aoa_abs_error_p95_deg")],
                         "Only a ran on solo: p95 absolute error 4 deg.")
        self.assertIsNone(next((n for n in self.doc.iter() if n.attrs.get("id") == "paper-table"), None))
        self.assertIn("leader_pos_rmse_m", metric_tables_extract(self.doc))
        images = sorted(img.attrs["src"] for img in self.doc.iter("img"))
        self.assertEqual(images, ["aoa_error_hist_moving.png", "aoa_error_vs_bearing_moving.png"])


class BadInput(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="leash-report-test-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_missing_summary(self):
        proc = run_report(self.tmp)
        self.assertEqual(proc.returncode, 2)
        self.assertIn(f"{os.path.join(self.tmp, 'summary.json')}: not found", proc.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "report", "index.html")))

    def test_invalid_json_names_line(self):
        with open(os.path.join(self.tmp, "summary.json"), "w") as handle:
            handle.write('{\n  "schema_version": 1,\n  "experiment": \n}\n')
        proc = run_report(self.tmp)
        self.assertEqual(proc.returncode, 2)
        self.assertRegex(proc.stderr, r"summary\.json:4:1: invalid JSON")

    def test_missing_field_and_unsupported_version(self):
        path = os.path.join(self.tmp, "summary.json")
        with open(path, "w") as handle:
            json.dump({"schema_version": 1, "experiment": "x", "spec": {}, "cases": []}, handle)
        proc = run_report(self.tmp)
        self.assertEqual(proc.returncode, 2)
        self.assertIn("summary.json: missing required field 'context'", proc.stderr)
        with open(path, "w") as handle:
            json.dump({"schema_version": 7}, handle)
        proc = run_report(self.tmp)
        self.assertEqual(proc.returncode, 2)
        self.assertIn("schema_version 7 is not supported", proc.stderr)

    def test_corrupt_csv_is_a_warning_not_a_crash(self):
        root = make_fixture.make_aoa_paper(os.path.join(self.tmp, "r"))
        bad = os.path.join(root, "runs", "open_space", "paper", "2", "aoa_estimates.csv")
        with open(bad, "a") as handle:
            handle.write("1,2,3\n")
        proc = run_report(root)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        doc = parse_html(os.path.join(root, "report", "index.html"))
        self.assertIn(f"{bad}:", doc.norm_text())
        self.assertIn("expected 7 fields", doc.norm_text())


if __name__ == "__main__":
    if "--update-golden" in sys.argv:
        sys.argv.remove("--update-golden")
        UPDATE_GOLDEN = True
    unittest.main(verbosity=2)
