#!/usr/bin/env python3
"""`leash merge OUT DIR...`: a spec run as 4 shards and merged equals the unsharded run (summary.json and
every table of results.sqlite, runtime metrics and context aside; a failed run included), and every
refusal (different specs, builds or splits, overlapping or missing shards, folders that are no shard)
is one exact message with exit code 2 that leaves OUT untouched.

Usage: test_merge.py LEASH_EXE SOURCE_DIR
"""
import json
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile
import unittest

import jsonschema

LEASH, SRC = sys.argv[1], sys.argv[2]
SPEC = os.path.join(SRC, "tests", "experiments", "fixtures", "tiny_aoa.yaml")
# 2 cases x 2 variants x 3 seeds: 12 runs, so that 4 shards split some (case, variant)s unevenly.
FAST = ["--seeds", "3", "--set", "protocol.duration_s=1", "--set", "protocol.bias_floor_step_deg=0",
        "--jobs", "1", "--no-progress"]
FAULT = "wall/plain_music/2"  # this run fails (LEASH_FAULT_INJECT) in the sharded and the unsharded run alike


def leash(*args, env=None, cwd=None):
    return leash_all([args], env=env, cwd=cwd)[0]


def leash_all(commands, env=None, cwd=None):
    """Runs the leash commands at once; their (exit code, stdout + stderr) in order."""
    e = dict(os.environ)
    e.update(env or {})
    procs = [subprocess.Popen([LEASH, *args], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=e,
                              cwd=cwd) for args in commands]
    return [(p.returncode, out) for p, out in ((p, p.communicate(timeout=120)[0]) for p in procs)]


def deterministic_summary(path):
    with open(path) as f:
        s = json.load(f)
    del s["context"]
    for c in s["cases"]:
        for name in [n for n in c["metrics"] if s["metrics_info"][n]["runtime"]]:
            del c["metrics"][name]
    return s


def tables(path, folder):
    """The database's content that must not depend on sharding: runs by (case, variant, seed) without
    their ids, times and folder; non-runtime metrics; metric_info; the context's keys."""
    db = sqlite3.connect(path)
    runtime = {n for (n,) in db.execute("SELECT name FROM metric_info WHERE runtime = 1")}
    runs = {}
    for case, variant, seed, params, status, error, run_dir in db.execute(
            'SELECT "case", variant, seed, params_json, status, error, run_dir FROM runs'):
        assert run_dir.startswith(folder + "/runs/"), run_dir
        runs[(case, variant, seed)] = (params, status, error, os.path.relpath(run_dir, folder))
    metrics = {}
    for case, variant, seed, name, value in db.execute(
            'SELECT "case", variant, seed, name, value FROM metrics JOIN runs ON runs.id = metrics.run_id'):
        if name not in runtime:
            metrics[(case, variant, seed, name)] = value
    info = sorted(db.execute("SELECT * FROM metric_info"))
    keys = sorted(k for (k,) in db.execute("SELECT key FROM context"))
    db.close()
    return runs, metrics, info, keys


class Merge(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="leash_merge_")
        cls.full = os.path.join(cls.tmp, "full")
        cls.shards = [os.path.join(cls.tmp, "shard%d" % k) for k in range(1, 5)]
        results = leash_all([("run", SPEC, "--out", cls.full, *FAST)] +
                            [("run", SPEC, "--out", d, "--shard", "%d/4" % k, *FAST)
                             for k, d in enumerate(cls.shards, 1)], env={"LEASH_FAULT_INJECT": FAULT})
        assert results[0][0] == 1, results[0][1]
        for code, out in results[1:]:
            assert code in (0, 1), out

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def path(self, name):
        return os.path.join(self.tmp, name)

    def copy_shard(self, k, name):
        d = self.path(name)
        shutil.rmtree(d, ignore_errors=True)
        shutil.copytree(self.shards[k - 1], d)
        return d

    def edit_summary(self, folder, edit):
        p = os.path.join(folder, "summary.json")
        with open(p) as f:
            s = json.load(f)
        edit(s)
        with open(p, "w") as f:
            json.dump(s, f)

    def refuse(self, dirs, message, out="refused"):
        out_dir = self.path(out)
        code, text = leash("merge", out_dir, *dirs)
        self.assertEqual((code, text), (2, "leash: " + message + "\n"))
        self.assertFalse(os.path.exists(out_dir))

    def test_merged_equals_unsharded(self):
        merged = self.path("merged")
        code, out = leash("merge", merged, *reversed(self.shards))
        self.assertEqual(code, 1, out)  # the injected failure is merged as it is
        self.assertEqual(out, "leash: merged 4 shards, 12 runs, 1 failed; summary: %s/summary.json\n"
                              "leash: failed run %s: fault injected by LEASH_FAULT_INJECT=%s\n" % (merged, FAULT, FAULT))
        a, b = deterministic_summary(os.path.join(self.full, "summary.json")), \
            deterministic_summary(os.path.join(merged, "summary.json"))
        self.assertEqual([(c["case"], c["variant"], c["seed_values"]) for c in b["cases"]],
                         [(c["case"], c["variant"], c["seed_values"]) for c in a["cases"]])
        self.assertEqual(b, a)
        merged_tables = tables(os.path.join(merged, "results.sqlite"), merged)
        full_tables = tables(os.path.join(self.full, "results.sqlite"), self.full)
        self.assertEqual(merged_tables[:3], full_tables[:3])
        self.assertEqual(merged_tables[3], sorted(full_tables[3] + ["merged_shards"]))
        with open(os.path.join(SRC, "experiments", "schemas", "summary.schema.json")) as f:
            schema = json.load(f)
        with open(os.path.join(merged, "summary.json")) as f:
            summary = json.load(f)
        jsonschema.validate(summary, schema)
        self.assertNotIn("shard", summary["context"])
        self.assertEqual([s["shard"] for s in summary["context"]["merged_shards"]], ["1/4", "2/4", "3/4", "4/4"])
        with open(os.path.join(merged, "spec.resolved.json")) as f, \
                open(os.path.join(self.full, "spec.resolved.json")) as g:
            self.assertEqual(f.read(), g.read())
        with open(os.path.join(merged, "runs", "free", "paper", "3", "run.json")) as f:
            self.assertEqual(json.load(f)["status"], "ok")

    def test_merge_replaces_an_old_results_folder(self):
        merged = self.path("merged_twice")
        self.assertEqual(leash("merge", merged, *self.shards)[0], 1)
        self.assertEqual(leash("merge", merged, *self.shards)[0], 1)
        self.assertEqual(tables(os.path.join(merged, "results.sqlite"), merged)[0].keys(),
                         tables(os.path.join(self.full, "results.sqlite"), self.full)[0].keys())

    def test_missing_shards(self):
        self.refuse(self.shards[:1] + self.shards[3:],
                    "shards 2/4, 3/4 are missing: merge needs every shard of the sweep (given: 1/4, 4/4)")
        self.refuse(self.shards[:3], "shard 4/4 is missing: merge needs every shard of the sweep (given: 1/4, 2/4, 3/4)")

    def test_overlapping_shards(self):
        again = self.copy_shard(2, "shard2_again")
        self.refuse(self.shards + [again], "%s: shard 2/4 again (%s is shard 2/4 too): overlapping shards; give each "
                                           "shard once" % (again, self.shards[1]))

    def test_different_spec(self):
        other = self.copy_shard(3, "other_spec")
        self.edit_summary(other, lambda s: s["spec"]["protocol"].update(duration_s=5))
        self.refuse(self.shards[:2] + [other, self.shards[3]],
                    "%s: its spec differs from %s's in field protocol: shards of different specs" % (other, self.shards[0]))
        other = self.copy_shard(3, "other_experiment")
        self.edit_summary(other, lambda s: s.update(experiment="else"))
        self.refuse(self.shards[:2] + [other, self.shards[3]],
                    "%s: experiment else, but %s is experiment tiny_aoa: shards of different specs" % (other, self.shards[0]))

    def test_different_set_overrides(self):
        other = self.path("other_set")
        code, out = leash("run", SPEC, "--out", other, "--shard", "2/4", *FAST, "--set", "protocol.duration_s=2")
        self.assertEqual(code, 0, out)

        def first_case(folder):
            with open(os.path.join(folder, "summary.json")) as f:
                return json.load(f)["cases"][0]
        mine, theirs = first_case(other), first_case(self.shards[0])
        self.assertEqual((mine["case"], mine["variant"]), (theirs["case"], theirs["variant"]))
        self.assertEqual(mine["params"]["protocol.duration_s"], 2)
        dump = lambda j: json.dumps(j, separators=(",", ":"), sort_keys=True)
        self.refuse([self.shards[0], other] + self.shards[2:],
                    "%s: case %s, variant %s sets %s, but in %s %s: shards of different --set overrides" % (
                        other, mine["case"], mine["variant"], dump(mine["params"]), self.shards[0],
                        dump(theirs["params"])))

    def test_different_build(self):
        other = self.copy_shard(4, "other_build")
        self.edit_summary(other, lambda s: s["context"].update(git_sha="0123abc"))
        with open(os.path.join(self.shards[0], "summary.json")) as f:
            context = json.load(f)["context"]
        self.refuse(self.shards[:3] + [other], "%s: git_sha 0123abc, but %s has %s: shards of different builds" % (
            other, self.shards[0], context["git_sha"]))
        # The build under test may itself be sanitized (CI's second step): the edited shard claims
        # another build than the one that wrote the others, whichever that is.
        claimed = "none" if context["sanitizers"] != "none" else "address,undefined"
        sanitized = self.copy_shard(4, "sanitized_build")
        self.edit_summary(sanitized, lambda s: s["context"].update(sanitizers=claimed))
        self.refuse(self.shards[:3] + [sanitized],
                    "%s: sanitizers %s, but %s has %s: shards of different builds" % (
                        sanitized, claimed, self.shards[0], context["sanitizers"]))

    def test_different_split(self):
        half = self.copy_shard(1, "half")
        self.edit_summary(half, lambda s: s["context"].update(shard="1/2"))
        self.refuse([self.shards[0], half], "%s: shard 1/2, but %s is shard 1/4: shards of different splits" % (
            half, self.shards[0]))

    def test_different_seeds(self):
        more = self.path("more_seeds")
        fast = [a if a != "3" else "4" for a in FAST]
        self.assertIn(leash("run", SPEC, "--out", more, "--shard", "3/4", *fast)[0], (0, 1))
        self.refuse(self.shards[:2] + [more, self.shards[3]],
                    "case free, variant plain_music has 4 runs across the shards, case free, variant paper 3: shards "
                    "of different --seeds, or runs missing from a shard")

    def test_shards_swapped(self):
        one, two = self.copy_shard(1, "labelled_2"), self.copy_shard(2, "labelled_1")
        self.edit_summary(one, lambda s: s["context"].update(shard="2/4"))
        self.edit_summary(two, lambda s: s["context"].update(shard="1/4"))
        self.refuse([one, two] + self.shards[2:],
                    "run free/paper/2 is in %s (shard 1/4) but belongs to shard 3/4: shards of different sweeps" % two)

    def test_one_seed_each_shard_holds_other_cases(self):
        one_seed = [a if a != "3" else "1" for a in FAST]
        full = self.path("one_seed_full")
        shards = [self.path("one_seed_%d" % k) for k in range(1, 5)]
        results = leash_all([("run", SPEC, "--out", full, *one_seed)] +
                            [("run", SPEC, "--out", d, "--shard", "%d/4" % k, *one_seed) for k, d in enumerate(shards, 1)])
        self.assertEqual([code for code, _ in results], [0] * 5, results)
        for d in shards:
            with open(os.path.join(d, "summary.json")) as f:
                self.assertEqual(len(json.load(f)["cases"]), 1)  # no shard shows the order of the cases
        merged = self.path("one_seed_merged")
        self.assertEqual(leash("merge", merged, *reversed(shards))[0], 0)
        self.assertEqual(deterministic_summary(os.path.join(merged, "summary.json")),
                         deterministic_summary(os.path.join(full, "summary.json")))

    def test_not_shards(self):
        self.refuse([self.full], "%s: not a shard: its summary.json has no context.shard (`leash run --shard K/N` "
                                 "writes one)" % self.full)
        self.refuse([self.path("nowhere")], "%s: not a results folder (no such folder)" % self.path("nowhere"))
        broken = self.copy_shard(1, "broken_json")
        with open(os.path.join(broken, "summary.json"), "w") as f:
            f.write('{"schema_version": 1,')
        code, text = leash("merge", self.path("refused"), broken)
        self.assertEqual(code, 2)
        self.assertTrue(text.startswith("leash: %s/summary.json: not valid JSON ([json.exception.parse_error" % broken),
                        text)
        with open(os.path.join(broken, "summary.json"), "w") as f:
            f.write('{"schema_version": 1e999}')
        code, text = leash("merge", self.path("refused"), broken)
        self.assertEqual((code, text), (2, "leash: %s/summary.json: not valid JSON ([json.exception.out_of_range.406] "
                                           "number overflow parsing '1e999')\n" % broken))
        no_db = self.copy_shard(1, "no_db")
        os.remove(os.path.join(no_db, "results.sqlite"))
        self.refuse([no_db], "%s: not a complete results folder (no results.sqlite)" % no_db)
        not_db = self.copy_shard(1, "not_db")
        with open(os.path.join(not_db, "results.sqlite"), "w") as f:
            f.write("x" * 4096)
        self.refuse([not_db], "%s/results.sqlite: not a leash results database (file is not a database)" % not_db)
        bad_shard = self.copy_shard(1, "bad_shard")
        self.edit_summary(bad_shard, lambda s: s["context"].update(shard="5/4"))
        self.refuse([bad_shard], '%s/summary.json: context.shard "5/4": expected "K/N" with 1 <= K <= N' % bad_shard)
        no_seeds = self.copy_shard(1, "no_seed_values")
        self.edit_summary(no_seeds, lambda s: s["cases"][1].pop("seed_values"))
        self.refuse([no_seeds], "%s/summary.json: cases[1].seed_values: required field missing" % no_seeds)
        disagree = self.copy_shard(1, "disagree")
        self.edit_summary(disagree, lambda s: s["cases"][0].update(seed_values=[7]))
        with open(os.path.join(self.shards[0], "summary.json")) as f:
            first = json.load(f)["cases"][0]
        self.refuse([disagree], "%s: results.sqlite and summary.json disagree: run %s/%s/7 is not in results.sqlite" % (
            disagree, first["case"], first["variant"]))

    def test_missing_run_folder(self):
        gone = self.copy_shard(1, "no_runs")
        shutil.rmtree(os.path.join(gone, "runs", "free", "paper", "1"))
        self.refuse([gone] + self.shards[1:], "%s/runs/free/paper/1: missing: the folder of run free/paper/1 (merge "
                                              "reads a shard folder with its runs/)" % gone)

    def test_out_is_a_shard(self):
        code, text = leash("merge", self.shards[0], *self.shards)
        self.assertEqual((code, text), (2, "leash: OUT %s: is the shard folder %s; merge into another folder\n" % (
            self.shards[0], self.shards[0])))
        self.assertTrue(os.path.exists(os.path.join(self.shards[0], "summary.json")))


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
