#!/usr/bin/env python3
"""The issue's claims about the shipped AoA experiments, checked on shortened runs (the shipped seeds,
fewer seconds per bearing: the error of a position is mostly static, so the pooled statistics change
little). Each claim compares the harness with the paper or one estimator with the other; none of them
can pass by construction.

Usage: test_paper_claims.py LEASH_EXE SOURCE_DIR
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

import yaml

LEASH, SRC = sys.argv[1], sys.argv[2]
SPECS = os.path.join(SRC, "experiments", "specs")


def only_variants(spec, variants):
    """A copy of the shipped `spec` with only `variants` (the ones the claims are about), so the test's
    time does not grow with every estimator added beside them. The variants' own definitions and
    everything else stay as shipped."""
    with open(os.path.join(SPECS, spec)) as f:
        doc = yaml.safe_load(f)
    missing = [v for v in variants if v not in doc.get("variants", {})]
    if missing:
        raise AssertionError(f"{spec} has no variant(s) {missing}")
    doc["variants"] = {v: doc["variants"][v] for v in variants}
    path = os.path.join(tempfile.mkdtemp(prefix="leash_claims_spec_"), spec)
    with open(path, "w") as f:
        yaml.safe_dump(doc, f, sort_keys=False)
    return path


def run(spec, *extra, variants=("paper", "plain_music")):
    out = tempfile.mkdtemp(prefix="leash_claims_")
    r = subprocess.run([LEASH, "run", only_variants(spec, variants), "--out", out, "--no-progress", *extra],
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise AssertionError(r.stdout + r.stderr)
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    return {(c["case"], c["variant"]): c["metrics"] for c in summary["cases"]}


def mean(metrics, name):
    return metrics[name]["mean"]


class AoaPaper(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.m = run("aoa_paper.yaml", "--set", "protocol.duration_s=10", "--set", "protocol.bias_floor_step_deg=0")

    def test_std_within_factor_two_of_the_paper(self):
        for case, paper_std in (("open_space", 11.0), ("elevated", 14.0), ("wall", 27.0)):
            std = mean(self.m[(case, "paper")], "aoa_error_std_deg")
            with self.subTest(case=case, std=std):
                self.assertGreaterEqual(std, paper_std / 2)
                self.assertLessEqual(std, paper_std * 2)

    def test_errors_grow_from_open_space_to_elevated_to_wall(self):
        for name in ("aoa_error_std_deg", "aoa_abs_error_p95_deg"):
            v = [mean(self.m[(c, "paper")], name) for c in ("open_space", "elevated", "wall")]
            with self.subTest(metric=name, values=v):
                self.assertLess(v[0], v[1])
                self.assertLess(v[1], v[2])

    def test_smoothing_and_cyclic_front_end_pay_where_they_should(self):
        for case in ("metal_wall", "interferer"):
            paper, plain = self.m[(case, "paper")], self.m[(case, "plain_music")]
            with self.subTest(case=case):
                self.assertLessEqual(mean(paper, "aoa_abs_error_p95_deg"), 0.8 * mean(plain, "aoa_abs_error_p95_deg"))
                self.assertLessEqual(mean(paper, "aoa_outlier_rate"), mean(plain, "aoa_outlier_rate"))


class AoaCrb(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.m = run("aoa_crb.yaml", "--seeds", "6", "--set", "protocol.duration_s=10")
        cls.snrs = sorted({int(case[4:-2]) for case, _ in cls.m})

    def test_plain_music_is_efficient_above_threshold(self):
        for snr in (s for s in self.snrs if 0 <= s <= 30):
            ratio = mean(self.m[(f"snr_{snr}db", "plain_music")], "aoa_rmse_over_crb")
            with self.subTest(snr=snr, ratio=ratio):
                self.assertLessEqual(ratio, 1.3)

    def test_paper_method_within_bound_plus_its_bias_floor(self):
        for snr in (s for s in self.snrs if 0 <= s <= 30):
            m = self.m[(f"snr_{snr}db", "paper")]
            bias = m["aoa_bias_floor_max_deg"]["max"]
            limit = 1.3 * math.sqrt(mean(m, "aoa_crb_deg") ** 2 + bias ** 2)
            with self.subTest(snr=snr, rmse=mean(m, "aoa_rmse_deg"), limit=limit):
                self.assertLessEqual(bias, 1.5)
                self.assertLessEqual(mean(m, "aoa_rmse_deg"), limit)

    def test_threshold_region_below_zero_db(self):
        # Below 0 dB the RMSE leaves the bound (plus the paper method's bias floor) by far: outliers.
        for variant in ("paper", "plain_music"):
            m = self.m[("snr_-15db", variant)]
            bias = m["aoa_bias_floor_max_deg"]["max"] if variant == "paper" else 0.0
            limit = 1.3 * math.sqrt(mean(m, "aoa_crb_deg") ** 2 + bias ** 2)
            with self.subTest(variant=variant, rmse=mean(m, "aoa_rmse_deg"), limit=limit):
                self.assertGreater(mean(m, "aoa_rmse_deg"), 2 * limit)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
