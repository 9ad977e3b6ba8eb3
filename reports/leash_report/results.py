"""Loading a leash results folder: DIR/summary.json (the contract) plus the per-run logs in DIR/runs/.

summary.json is required and validated (a bad one raises InputError naming the file and the field);
the per-run files are optional extras for the figures: a missing or unreadable CSV becomes a warning
shown in the report, never a crash.
"""

import csv
import json
import math
import os
from dataclasses import dataclass, field

from . import SUPPORTED_SCHEMA_VERSIONS

STAT_KEYS = ("mean", "std", "median", "p95", "min", "max", "n", "values")

AOA_ESTIMATES_CSV = "aoa_estimates.csv"
AOA_BIAS_CSV = "aoa_bias.csv"
TRAJECTORIES_CSV = "trajectories.csv"
ESTIMATES_CSV = "estimates.csv"
WORLD_JSON = "world.json"
RUN_JSON = "run.json"


class InputError(Exception):
    """A results folder that cannot be reported on; the message names the file and what is wrong."""


@dataclass
class CaseResult:
    """One (case, variant) entry of summary.json with its per-metric statistics over seeds."""

    case: str
    variant: str
    params: dict
    seeds: int
    seed_values: list
    failed_runs: int
    metrics: dict  # NAME -> {mean, std, median, p95, min, max, n, values, ci95}
    warnings: list = None  # [{"seed": S, "message": TEXT}]: what the runs skipped or could not score

    def stat(self, metric, key="mean"):
        """The statistic `key` of `metric`, or None when the metric or the value is missing."""
        entry = self.metrics.get(metric)
        if not entry:
            return None
        value = entry.get(key)
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            return float(value) if math.isfinite(value) else None
        return None

    def ci95(self, metric):
        """The 95 % confidence interval [lo, hi] of `metric`'s mean, or None."""
        entry = self.metrics.get(metric) or {}
        ci = entry.get("ci95")
        if isinstance(ci, list) and len(ci) == 2 and all(isinstance(v, (int, float)) for v in ci):
            return (float(ci[0]), float(ci[1]))
        return None


@dataclass
class RunRecord:
    """One run's run.json: where it lives, its status and its error message (empty when ok)."""

    case: str
    variant: str
    seed: str
    status: str
    error: str
    path: str


@dataclass
class SeriesTable:
    """Columns of one CSV as float arrays (NaN where a field was empty or not a number)."""

    columns: dict = field(default_factory=dict)
    rows: int = 0

    def get(self, name):
        return self.columns.get(name)


def _require(obj, key, where, types):
    if key not in obj:
        raise InputError(f"{where}: missing required field '{key}'")
    value = obj[key]
    if not isinstance(value, types) or isinstance(value, bool) and bool not in _as_tuple(types):
        expected = " or ".join(t.__name__ for t in _as_tuple(types))
        raise InputError(f"{where}: field '{key}' must be {expected}, got {type(value).__name__}")
    return value


def _as_tuple(types):
    return types if isinstance(types, tuple) else (types,)


def read_csv_columns(path):
    """Read a CSV with a header line into a SeriesTable of float columns.

    Raises InputError naming the file and line when a row has the wrong number of fields.
    """
    with open(path, newline="") as handle:
        reader = csv.reader(handle)
        try:
            header = next(reader)
        except StopIteration:
            return SeriesTable()
        header = [h.strip() for h in header]
        data = [[] for _ in header]
        for row in reader:
            if not row:
                continue
            if len(row) != len(header):
                raise InputError(f"{path}:{reader.line_num}: expected {len(header)} fields "
                                 f"({','.join(header)}), got {len(row)}")
            for column, text in zip(data, row):
                try:
                    column.append(float(text))
                except ValueError:
                    column.append(math.nan)
    import numpy as np
    return SeriesTable({name: np.asarray(col, dtype=float) for name, col in zip(header, data)},
                       len(data[0]) if data else 0)


class Results:
    """A loaded results folder. Construct with `Results.load(dir)`."""

    def __init__(self, root, summary):
        self.root = root
        self.summary = summary
        self.warnings = []  # problems with optional per-run files, shown in the report banner
        self._csv_cache = {}
        self._parse(summary)
        self.runs = self._scan_runs()

    @classmethod
    def load(cls, root):
        """Load and validate DIR/summary.json; raises InputError with the file and field on bad input."""
        root = os.path.abspath(root)
        if not os.path.isdir(root):
            raise InputError(f"{root}: not a directory (expected a leash results folder)")
        path = os.path.join(root, "summary.json")
        if not os.path.isfile(path):
            raise InputError(f"{path}: not found (a results folder is complete only when summary.json "
                             f"exists; was the run interrupted?)")
        try:
            with open(path) as handle:
                summary = json.load(handle)
        except json.JSONDecodeError as err:
            raise InputError(f"{path}:{err.lineno}:{err.colno}: invalid JSON: {err.msg}") from None
        except OSError as err:
            raise InputError(f"{path}: cannot read: {err.strerror}") from None
        if not isinstance(summary, dict):
            raise InputError(f"{path}: top level must be an object")
        return cls(root, summary)

    # -- summary.json -------------------------------------------------------------------------

    def _parse(self, s):
        where = os.path.join(self.root, "summary.json")
        version = _require(s, "schema_version", where, int)
        if version not in SUPPORTED_SCHEMA_VERSIONS:
            raise InputError(f"{where}: schema_version {version} is not supported (this report reads "
                             f"{', '.join(map(str, SUPPORTED_SCHEMA_VERSIONS))})")
        self.experiment = _require(s, "experiment", where, str)
        self.spec = _require(s, "spec", where, dict)
        self.context = _require(s, "context", where, dict)
        for key in ("git_sha", "build_type", "host", "started_at"):
            _require(self.context, key, f"{where}: context", str)
        description = self.spec.get("description", s.get("description", ""))
        self.description = description if isinstance(description, str) else ""
        info = s.get("metrics_info", {})
        self.metrics_info = info if isinstance(info, dict) else {}

        self.cases = []
        for index, entry in enumerate(_require(s, "cases", where, list)):
            at = f"{where}: cases[{index}]"
            if not isinstance(entry, dict):
                raise InputError(f"{at}: must be an object")
            metrics = _require(entry, "metrics", at, dict)
            for name, stats in metrics.items():
                if not isinstance(stats, dict):
                    raise InputError(f"{at}: metrics.{name} must be an object")
            failed = entry.get("failed_runs", 0)
            warnings = entry.get("warnings", [])
            warnings = [w for w in warnings if isinstance(w, dict) and isinstance(w.get("message"), str)] \
                if isinstance(warnings, list) else []
            self.cases.append(CaseResult(
                case=_require(entry, "case", at, str),
                variant=_require(entry, "variant", at, str),
                params=_require(entry, "params", at, dict),
                seeds=_require(entry, "seeds", at, int),
                seed_values=_require(entry, "seed_values", at, list),
                failed_runs=failed if isinstance(failed, int) else 0,
                metrics=metrics,
                warnings=warnings))

        self.case_names = _unique(c.case for c in self.cases)
        self.variant_names = _unique(c.variant for c in self.cases)
        self._index = {(c.case, c.variant): c for c in self.cases}

    def entry(self, case, variant):
        """The CaseResult for (case, variant), or None when that pair was not run."""
        return self._index.get((case, variant))

    def variants_of(self, case):
        """Variants run for `case`, in the order of the experiment's variant list."""
        return [v for v in self.variant_names if (case, v) in self._index]

    def metric_names(self):
        """Every metric name that appears in any case, in first-seen order."""
        return _unique(name for c in self.cases for name in c.metrics)

    # -- runs/ ------------------------------------------------------------------------------------

    def run_dir(self, case, variant, seed):
        return os.path.join(self.root, "runs", case, variant, str(seed))

    def seed_dirs(self, case, variant):
        """Existing run directories of (case, variant), in seed order (numeric where possible)."""
        base = os.path.join(self.root, "runs", case, variant)
        if not os.path.isdir(base):
            return []
        names = [n for n in os.listdir(base) if os.path.isdir(os.path.join(base, n))]
        names.sort(key=lambda n: (0, int(n), n) if n.lstrip("-").isdigit() else (1, 0, n))
        return [(n, os.path.join(base, n)) for n in names]

    def _scan_runs(self):
        runs = []
        for case in self.case_names:
            for variant in self.variants_of(case):
                for seed, path in self.seed_dirs(case, variant):
                    file = os.path.join(path, RUN_JSON)
                    if not os.path.isfile(file):
                        continue
                    try:
                        with open(file) as handle:
                            info = json.load(handle)
                    except (OSError, json.JSONDecodeError) as err:
                        self.warnings.append(f"{file}: unreadable ({err})")
                        continue
                    if not isinstance(info, dict):
                        self.warnings.append(f"{file}: top level is not an object")
                        continue
                    runs.append(RunRecord(case, variant, seed, str(info.get("status", "unknown")),
                                          str(info.get("error") or ""), file))
        return runs

    def failed_runs(self):
        """Failed runs as (case, variant, seed or None, error text).

        Runs with a run.json whose status is not "ok" are listed one by one; summary counts
        (failed_runs) not backed by run.json files are listed as one line per (case, variant).
        """
        listed = {}
        failures = []
        for run in self.runs:
            if run.status != "ok":
                failures.append((run.case, run.variant, run.seed,
                                 run.error or f"status '{run.status}', no error message recorded"))
                listed[(run.case, run.variant)] = listed.get((run.case, run.variant), 0) + 1
        for c in self.cases:
            missing = c.failed_runs - listed.get((c.case, c.variant), 0)
            if missing > 0:
                failures.append((c.case, c.variant, None,
                                 f"{missing} failed run(s) counted in summary.json without a run.json"))
        return failures

    def run_warnings(self):
        """What the runs reported skipping or not scoring, as (case, variant, message, [seeds]): one
        entry per distinct message of a (case, variant), with the seeds that reported it."""
        out = []
        for c in self.cases:
            grouped = {}
            for w in c.warnings or []:
                grouped.setdefault(w["message"], []).append(w.get("seed"))
            out += [(c.case, c.variant, message, seeds) for message, seeds in grouped.items()]
        return out

    def load_json(self, case, variant, filename):
        """The first seed's `filename` (JSON) for (case, variant), or None; unreadable files are skipped
        and recorded in `warnings`."""
        for _, path in self.seed_dirs(case, variant):
            file = os.path.join(path, filename)
            if not os.path.isfile(file):
                continue
            try:
                with open(file) as handle:
                    return json.load(handle)
            except (OSError, json.JSONDecodeError) as err:
                self.warnings.append(f"{file}: unreadable ({err}); file skipped")
        return None

    def load_csv(self, case, variant, filename):
        """Per-seed tables of `filename` for (case, variant): list of (seed, SeriesTable).

        Unreadable files are skipped and recorded in `warnings`.
        """
        key = (case, variant, filename)
        if key in self._csv_cache:
            return self._csv_cache[key]
        tables = []
        for seed, path in self.seed_dirs(case, variant):
            file = os.path.join(path, filename)
            if not os.path.isfile(file):
                continue
            try:
                tables.append((seed, read_csv_columns(file)))
            except InputError as err:
                self.warnings.append(f"{err} (file skipped)")
            except OSError as err:
                self.warnings.append(f"{file}: cannot read ({err.strerror}); file skipped")
        self._csv_cache[key] = tables
        return tables

    def has_csv(self, filename):
        """True when any run directory holds `filename`."""
        return any(self.load_csv(c, v, filename) for c in self.case_names for v in self.variants_of(c))


def _unique(items):
    seen = {}
    for item in items:
        seen.setdefault(item, None)
    return list(seen)
