#!/usr/bin/env python3
"""Runs every shipped spec (experiments/specs/*.yaml and the scenes in experiments/specs/scenes/) in a
reduced form (a recorded bag: its first 10 s) and validates its summary.json
against the results schema. The schema is the repository's copy (experiments/schemas/); when the
shared original is present (../shared/schemas/), the copy must equal it.

Usage: test_shipped_specs.py LEASH_EXE SOURCE_DIR
"""
import glob
import json
import os
import re
import subprocess
import sys
import tempfile
import unittest

import jsonschema

LEASH, SRC = sys.argv[1], sys.argv[2]
SCHEMA = os.path.join(SRC, "experiments", "schemas", "summary.schema.json")
SHARED = os.path.join(SRC, "..", "shared", "schemas", "summary.schema.json")
# Small enough for CI, large enough that every metric is computed (two seeds for the interval), per kind.
REDUCE = {
    "aoa": ["--seeds", "2", "--set", "protocol.duration_s=1", "--set", "protocol.bias_floor_step_deg=90",
            "--no-progress"],
    "scene": ["--seeds", "2", "--set", "scene.duration_s=2", "--no-progress"],
    "follow": ["--seeds", "2", "--set", "scene.duration_s=2", "--set", "source.ros1.duration_s=10", "--no-progress"],
}
DATASETS = os.path.join(SRC, "..", "shared", "datasets")
ETHUCY = os.path.join(DATASETS, "ethucy")


def kind_of(spec):
    with open(spec) as f:
        for line in f:
            if line.startswith("kind:"):
                return line.split(":", 1)[1].strip()
    return None


def missing_datasets(spec):
    """The ../shared/datasets folders the spec names (e.g. the ROS1 bag's) that are absent."""
    with open(spec) as f:
        names = set(re.findall(r"shared/datasets/([A-Za-z0-9_.-]+)/", f.read()))
    return sorted(n for n in names if not os.path.isdir(os.path.join(DATASETS, n)))


def needs_ethucy(spec):
    with open(spec) as f:
        text = f.read()
    return "ethucy" in text and ("crowd_ethucy" in text or "datasets/ethucy" in text)


class ShippedSpecs(unittest.TestCase):
    def test_schema_copy_matches_shared(self):
        if not os.path.exists(SHARED):
            self.skipTest("../shared/schemas absent (fresh clone): nothing to compare")
        with open(SCHEMA) as a, open(SHARED) as b:
            self.assertEqual(json.load(a), json.load(b))

    def test_every_spec_output_matches_schema(self):
        with open(SCHEMA) as f:
            schema = json.load(f)
        specs = sorted(glob.glob(os.path.join(SRC, "experiments", "specs", "*.yaml")) +
                       glob.glob(os.path.join(SRC, "experiments", "specs", "scenes", "*.yaml")))
        self.assertGreater(len(specs), 7)
        for spec in specs:
            with self.subTest(spec=os.path.relpath(spec, SRC)), tempfile.TemporaryDirectory() as out:
                if needs_ethucy(spec) and not os.path.isdir(ETHUCY):
                    self.skipTest("../shared/datasets/ethucy absent (fresh clone): " + os.path.basename(spec))
                if missing_datasets(spec):
                    self.skipTest("../shared/datasets/" + ", ".join(missing_datasets(spec)) +
                                  " absent (fresh clone): " + os.path.basename(spec))
                kind = kind_of(spec)
                self.assertIn(kind, REDUCE, spec)
                r = subprocess.run([LEASH, "run", spec, "--out", out] + REDUCE[kind], capture_output=True, text=True)
                self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
                with open(os.path.join(out, "summary.json")) as f:
                    summary = json.load(f)
                jsonschema.validate(summary, schema)
                self.assertGreater(len(summary["cases"]), 0)
                for case in summary["cases"]:
                    self.assertEqual(case["failed_runs"], 0, case["case"])
                    for name, stats in case["metrics"].items():
                        self.assertIn(name, summary["metrics_info"], name)
                        self.assertEqual(len(stats["values"]), case["seeds"], name)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
