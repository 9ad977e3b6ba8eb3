#!/usr/bin/env python3
"""`leash gate` end to end.

Usage: test_gate.py LEASH_EXE SOURCE_DIR GROUP
  errors  bad input (exit 2, exact messages) and --update, on hand-made summary.json files (no runs)
  aoa     experiments/specs/gate_smoke.yaml: passes against reports/baselines/gate_smoke.json, fails
          (exit 1) with --set estimator.type=plain_music
  follow  experiments/specs/gate_smoke_follow.yaml likewise, failing with a 25-estimate AoA median window
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

LEASH, SRC, GROUP = sys.argv[1], sys.argv[2], sys.argv[3]
SPECS = os.path.join(SRC, "experiments", "specs")
BASELINES = os.path.join(SRC, "reports", "baselines")


def leash(*args):
    return subprocess.run([LEASH, *args], capture_output=True, text=True, timeout=240)


def summary(experiment="e", values=None, failed_runs=0, gate=True):
    values = values or [1.0] * 3
    spec = {"experiment": experiment, "kind": "aoa"}
    if gate:
        spec["gate"] = {"rules": [{"metric": "aoa_rmse_deg", "tolerance": 0.1, "abs_tolerance": 0}]}
    return {"schema_version": 1, "experiment": experiment, "spec": spec, "context": {},
            "cases": [{"case": "c", "variant": "v", "params": {}, "seeds": len(values), "failed_runs": failed_runs,
                       "seed_values": list(range(1, len(values) + 1)),
                       "metrics": {"aoa_rmse_deg": {"values": values}}}]}


def write_folder(root, name, content):
    folder = os.path.join(root, name)
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "summary.json"), "w") as f:
        json.dump(content, f)
    return folder


class GateErrors(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def assertFails(self, args, code, message):
        r = leash(*args)
        self.assertEqual(r.returncode, code, r.stdout + r.stderr)
        self.assertEqual(r.stderr, "leash: " + message + "\n")

    def test_bad_input_exits_2_with_one_message(self):
        base = os.path.join(self.root, "base.json")
        d = write_folder(self.root, "r", summary())
        missing = os.path.join(self.root, "nope")
        self.assertFails(["gate", missing, "--baseline", base], 2, missing + ": not a results folder (no such folder)")
        self.assertFails(["gate", d, "--baseline", base], 2,
                         base + ": no such baseline; create it with leash gate " + d + " --update --baseline " + base)
        bare = write_folder(self.root, "bare", summary(gate=False))
        self.assertFails(["gate", bare, "--baseline", base], 2,
                         os.path.join(bare, "summary.json") +
                         ": its spec has no gate: section; add one to the spec or give --rules FILE")
        rules = os.path.join(self.root, "rules.yaml")
        with open(rules, "w") as f:
            f.write("gate:\n  rules:\n    - metric: aoa_rmse_deg\n    - metric: aoa_rmse_dg\n")
        self.assertFails(["gate", bare, "--baseline", base, "--rules", rules], 2,
                         rules + ":4: gate.rules[1].metric: unknown metric \"aoa_rmse_dg\"; did you mean aoa_rmse_deg? "
                         "(`leash list` names every metric)")
        other = write_folder(self.root, "other", summary(experiment="other"))
        with open(base, "w") as f:
            json.dump(summary(), f)
        self.assertFails(["gate", other, "--baseline", base], 2,
                         os.path.join(other, "summary.json") + " is experiment \"other\", the baseline " + base +
                         " is experiment \"e\": a baseline gates the experiment it came from")
        with open(base, "w") as f:
            f.write("{\"experiment\": \"e\", \"cases\": [{\"case\": 1}]}")
        self.assertFails(["gate", d, "--baseline", base], 2, base + ": cases[0].case: expected a string")
        failed = write_folder(self.root, "failed", summary(failed_runs=1))
        self.assertFails(["gate", failed, "--update", "--baseline", base], 2,
                         os.path.join(failed, "summary.json") +
                         ": case c variant v has 1 failed runs; a baseline comes from a complete run")

    def test_a_bad_gate_section_is_refused_when_the_spec_is_read(self):
        spec = os.path.join(self.root, "s.yaml")
        with open(os.path.join(SPECS, "gate_smoke.yaml")) as f:
            text = f.read()
        with open(spec, "w") as f:
            f.write(text.replace("      test: rank\n", "      test: rnak\n", 1))
        line = text[:text.index("      test: rank\n")].count("\n") + 1
        self.assertFails(["validate", spec], 2,
                         "%s:%d: gate.rules[0].test: unknown test \"rnak\"; did you mean rank? (expected threshold, "
                         "rank, wilcoxon, mann_whitney, fisher)" % (spec, line))
        self.assertFails(["validate", os.path.join(SPECS, "gate_smoke.yaml"), "--set", "gate.alpha=2"], 2,
                         "--set gate.alpha: must be in (0, 0.5]")

    def test_update_says_what_changed_and_the_gate_then_passes(self):
        base = os.path.join(self.root, "baselines", "b.json")
        first = write_folder(self.root, "first", summary(values=[1.0, 1.0, 1.0]))
        r = leash("gate", first, "--update", "--baseline", base)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stdout, "leash: created the baseline %s from %s (1 cases x variants)\n" %
                         (base, os.path.join(first, "summary.json")))
        worse = write_folder(self.root, "worse", summary(values=[1.2, 1.2, 1.2]))
        r = leash("gate", worse, "--baseline", base)
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn("regressed <--", r.stdout)
        with open(os.path.join(worse, "gate.json")) as f:
            verdict = json.load(f)
        self.assertEqual(verdict["verdict"], "fail")
        self.assertEqual([row["verdict"] for row in verdict["rows"]], ["regressed"])
        self.assertAlmostEqual(verdict["rows"][0]["allowance"], 0.1)
        md = os.path.join(self.root, "gate.md")
        r = leash("gate", worse, "--baseline", base, "--markdown", md)
        with open(md) as f:
            self.assertTrue(f.read().startswith("## leash gate: FAIL: 1 of 1 rows regressed or missing"))
        r = leash("gate", worse, "--update", "--baseline", base)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stdout.splitlines()[:2],
                         ["leash: changes against the old baseline %s:" % base,
                          "  rule 1 aoa_rmse_deg c/v: 1 -> 1.2 (+0.2 (+20.0%), regressed)"])
        r = leash("gate", worse, "--baseline", base)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("PASS: 0 of 1 rows regressed or missing", r.stdout)

    def test_runtime_rules_gate_only_within_one_build(self):
        rules = os.path.join(self.root, "runtime.yaml")
        with open(rules, "w") as f:
            f.write("gate:\n  rules:\n    - {metric: runtime_aoa_p50_ms, ratio_to: {variant: ref}}\n"
                    "    - {metric: aoa_rmse_deg, tolerance: 0.1}\n")

        def folder(name, compiler, sanitizers, rmse):
            s = summary(values=[rmse] * 3, gate=False)
            s["context"] = {"build_type": "Release", "compiler": compiler, "sanitizers": sanitizers}
            ref = json.loads(json.dumps(s["cases"][0]))
            ref["variant"] = "ref"
            s["cases"].append(ref)
            for c in s["cases"]:
                c["metrics"]["runtime_aoa_p50_ms"] = {"values": [0.1] * 3}
            return write_folder(self.root, name, s)
        base = os.path.join(self.root, "b.json")
        release = folder("release", "GNU 12.2.0", "none", 1.0)
        self.assertEqual(leash("gate", release, "--update", "--baseline", base, "--rules", rules).returncode, 0)
        asan = folder("asan", "Clang 14.0.6", "address,undefined", 1.5)
        self.assertFails(["gate", asan, "--baseline", base, "--rules", rules], 2,
                         rules + ":3: rule 1 (runtime_aoa_p50_ms): a runtime rule compares runs of one build, but " +
                         os.path.join(asan, "summary.json") + " comes from Release, Clang 14.0.6, sanitizers "
                         "address,undefined and the baseline " + base + " from Release, GNU 12.2.0, sanitizers none: "
                         "run the gate from the baseline's build, or refresh the baseline from this one (--update)")
        r = leash("gate", asan, "--update", "--baseline", base, "--rules", rules)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stdout.splitlines()[:4],
                         ["leash: the old baseline comes from Release, GNU 12.2.0, sanitizers none, the results from "
                          "Release, Clang 14.0.6, sanitizers address,undefined: its runtime rules are not compared",
                          "leash: changes against the old baseline %s:" % base,
                          "  rule 2 aoa_rmse_deg c/v: 1 -> 1.5 (+0.5 (+50.0%), regressed)",
                          "  rule 2 aoa_rmse_deg c/ref: 1 -> 1.5 (+0.5 (+50.0%), regressed)"])
        self.assertEqual(leash("gate", asan, "--baseline", base, "--rules", rules).returncode, 0)


    def test_update_checks_the_rules_against_the_new_baseline_only(self):
        base = os.path.join(self.root, "b.json")
        rules = os.path.join(self.root, "rank.yaml")
        with open(rules, "w") as f:
            f.write("gate:\n  rules:\n    - {metric: aoa_rmse_deg, test: rank}\n")
        few = write_folder(self.root, "few", summary(values=[1.0, 2.0, 3.0]))
        self.assertFails(["gate", few, "--update", "--baseline", base, "--rules", rules], 2,
                         rules + ":3: rule 1 (aoa_rmse_deg) on case c variant v: wilcoxon needs at least 9 seeds "
                         "defined in both files, has 3")
        self.assertFalse(os.path.exists(base))
        self.assertEqual(leash("gate", few, "--update", "--baseline", base).returncode, 0)  # its own threshold rule
        nine = write_folder(self.root, "nine", summary(values=[float(i) for i in range(1, 10)]))
        r = leash("gate", nine, "--update", "--baseline", base, "--rules", rules)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(r.stdout.startswith("leash: the old baseline %s cannot be compared (" % base), r.stdout)
        self.assertTrue(r.stdout.endswith("; replacing it\nleash: updated the baseline %s from %s (1 cases x variants)\n"
                                          % (base, os.path.join(nine, "summary.json"))), r.stdout)
        self.assertEqual(leash("gate", nine, "--baseline", base, "--rules", rules).returncode, 0)


class GateSmoke(unittest.TestCase):
    """The shipped smoke spec passes against its committed baseline and fails on a worse build."""
    SPEC = None
    WORSE = None
    MUST_REGRESS = None

    def run_gate(self, out, sets):
        args = ["run", os.path.join(SPECS, self.SPEC + ".yaml"), "--out", out, "--no-progress", "--jobs", "2"]
        for s in sets:
            args += ["--set", s]
        r = leash(*args)
        self.assertEqual(r.returncode, 0, r.stderr)
        r = leash("gate", out, "--baseline", os.path.join(BASELINES, self.SPEC + ".json"))
        with open(os.path.join(out, "gate.json")) as f:
            return r, json.load(f)

    def test_passes_on_the_baseline_and_fails_on_a_worse_variant(self):
        with tempfile.TemporaryDirectory() as tmp:
            r, verdict = self.run_gate(os.path.join(tmp, "same"), [])
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            self.assertEqual(verdict["verdict"], "pass")
            rows = [row for row in verdict["rows"] if not row["metric"].startswith("runtime_")]
            self.assertTrue(rows)
            # Deterministic metrics reproduce the baseline: bit for bit with the compiler that wrote it, to
            # rounding with another (the sanitizer step builds with clang).
            for row in rows:
                self.assertAlmostEqual(row["current"], row["baseline"], delta=1e-9 * max(1.0, abs(row["baseline"])),
                                       msg=row)
            r, verdict = self.run_gate(os.path.join(tmp, "worse"), self.WORSE)
            self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
            regressed = sorted(row["metric"] for row in verdict["rows"] if row["verdict"] == "regressed")
            self.assertEqual(regressed, self.MUST_REGRESS, r.stdout)


class GateSmokeAoa(GateSmoke):
    SPEC = "gate_smoke"
    WORSE = ["estimator.type=plain_music"]
    MUST_REGRESS = ["aoa_abs_error_p95_deg", "aoa_bias_floor_max_deg"]


class GateSmokeFollow(GateSmoke):
    SPEC = "gate_smoke_follow"
    WORSE = ["pipeline.tracker.beacon_only.median_window=25"]
    MUST_REGRESS = ["aoa_abs_error_median_deg", "aoa_in_gate_rate"]


if __name__ == "__main__":
    suites = {"errors": GateErrors, "aoa": GateSmokeAoa, "follow": GateSmokeFollow}
    suite = unittest.TestLoader().loadTestsFromTestCase(suites[GROUP])
    sys.exit(0 if unittest.TextTestRunner(verbosity=2).run(suite).wasSuccessful() else 1)
