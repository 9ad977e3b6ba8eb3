"""Table contents computed from a Results object: per-case metric tables, the paper comparison and
the generated "honest statements". Rendering to HTML is in page.py; everything here is plain data
so tests can check it without parsing HTML."""

import json
import os
from dataclasses import dataclass, field

from .metrics import better_of, fmt_number, headline, metric_info, order_metrics
from .results import InputError

# Metrics the honest statements compare, in order, with the words used for them.
HEADLINE_METRICS = (
    ("leader_id_accuracy", "identity accuracy"),
    ("wrong_lock_events", "wrong locks"),
    ("aoa_abs_error_p95_deg", "p95 absolute error"),
    ("aoa_outlier_rate", "outlier rate"),
)


@dataclass
class Cell:
    """One variant's statistics of one metric in one case."""

    mean: float = None
    std: float = None
    ci95: tuple = None
    n: int = 0
    best: bool = False
    headline: float = None  # the value under the metric's aggregation (== mean for "mean")


@dataclass
class MetricRow:
    info: object  # MetricInfo
    cells: list = field(default_factory=list)  # one Cell per variant, in MetricTable.variants order


@dataclass
class MetricTable:
    case: str
    variants: list
    rows: list
    seeds: dict  # variant -> number of seeds
    failed: dict  # variant -> failed runs


def metric_tables(results):
    """One MetricTable per case: every metric that any variant of the case reports, with mean, std,
    95 % CI and n per variant, and the best variant(s) marked for metrics with a direction."""
    tables = []
    for case in results.case_names:
        variants = results.variants_of(case)
        entries = [results.entry(case, v) for v in variants]
        names = order_metrics({n for e in entries for n in e.metrics}, results.metrics_info)
        rows = []
        for name in names:
            info = metric_info(name, results.metrics_info)
            cells = []
            for e in entries:
                stats = e.metrics.get(name) or {}
                n = stats.get("n")
                cells.append(Cell(e.stat(name, "mean"), e.stat(name, "std"), e.ci95(name),
                                  n if isinstance(n, int) else 0, False, headline(e, info)))
            for i in better_of([c.headline for c in cells], info.better):
                cells[i].best = True
            rows.append(MetricRow(info, cells))
        tables.append(MetricTable(case, variants, rows,
                                  {v: e.seeds for v, e in zip(variants, entries)},
                                  {v: e.failed_runs for v, e in zip(variants, entries)}))
    return tables


# -- paper comparison ---------------------------------------------------------------------------


@dataclass
class PaperRow:
    case: str
    condition: str
    label: str
    metric: str
    unit: str
    paper: float
    harness: float  # mean over seeds of the paper variant, None when missing
    harness_std: float
    n: int
    ratio: float
    within_factor: float  # None when the row asks for no factor check
    within: bool  # None when not checked or not computable
    notes: str
    beside: list = field(default_factory=list)  # [(variant, mean over seeds or None)] of the entry's `beside`


@dataclass
class PaperComparison:
    experiment: str
    variant: str
    source: str
    rows: list
    notes: list
    missing_cases: list  # paper cases with no harness results


def load_paper_values(path):
    """The paper_values.json contents; raises InputError naming the file when it is unreadable."""
    try:
        with open(path) as handle:
            values = json.load(handle)
    except json.JSONDecodeError as err:
        raise InputError(f"{path}:{err.lineno}:{err.colno}: invalid JSON: {err.msg}") from None
    except OSError as err:
        raise InputError(f"{path}: cannot read paper values: {err.strerror}") from None
    if not isinstance(values, dict):
        raise InputError(f"{path}: top level must be an object keyed by experiment name")
    return values


def default_paper_values_path():
    return os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "paper_values.json")


def paper_comparison(results, paper_values):
    """Paper vs harness for this experiment, or None when paper_values has no entry for it."""
    entry = paper_values.get(results.experiment)
    seen = {results.experiment}
    while isinstance(entry, dict) and isinstance(entry.get("same_as"), str) and entry["same_as"] not in seen:
        seen.add(entry["same_as"])
        entry = paper_values.get(entry["same_as"])
    if not isinstance(entry, dict):
        return None
    variant = entry.get("variant", "paper")
    beside = [v for v in entry.get("beside", []) if isinstance(v, str) and v != variant and v in results.variant_names]
    rows, missing = [], []
    for case, spec in (entry.get("cases") or {}).items():
        result = results.entry(case, variant)
        if result is None:
            missing.append(case)
        for value in spec.get("values", []):
            metric = value["metric"]
            paper = float(value["paper"])
            harness = result.stat(metric, "mean") if result else None
            harness_std = result.stat(metric, "std") if result else None
            n = (result.metrics.get(metric) or {}).get("n", 0) if result else 0
            ratio = harness / paper if harness is not None and paper != 0 else None
            factor = value.get("within_factor")
            within = None
            if factor is not None and ratio is not None:
                within = (1.0 / factor) <= ratio <= factor
            unit = value.get("unit", metric_info(metric, results.metrics_info).unit)
            rows.append(PaperRow(case, spec.get("condition", ""), value.get("label", metric), metric,
                                 unit, paper, harness, harness_std, n if isinstance(n, int) else 0,
                                 ratio, factor, within, spec.get("notes", ""),
                                 [(v, results.entry(case, v).stat(metric, "mean") if results.entry(case, v) else None)
                                  for v in beside]))
    notes = entry.get("notes", [])
    notes = [notes] if isinstance(notes, str) else list(notes)
    return PaperComparison(results.experiment, variant, entry.get("source", ""), rows, notes, missing)


# -- honest statements --------------------------------------------------------------------------


@dataclass
class Statement:
    case: str
    metric: str
    winner: str  # None on a tie or when nothing is comparable
    text: str


def _ci_note(results, case, a, b, metric):
    ea, eb = results.entry(case, a), results.entry(case, b)
    ca, cb = ea.ci95(metric), eb.ci95(metric)
    if ca is None or cb is None:
        return ""
    seeds = min(ea.seeds, eb.seeds)
    if ca[1] < cb[0] or cb[1] < ca[0]:
        return " (95 % CIs do not overlap)"
    return f" (95 % CIs overlap: not significant with {seeds} seed{'s' if seeds != 1 else ''})"


def headline_metrics(results):
    """The (metric, words) pairs the statements use: the tracking and AoA headline metrics the results have, else
    the first two non-runtime metrics with a direction."""
    names = set(results.metric_names())
    chosen = [(m, words) for m, words in HEADLINE_METRICS if m in names]
    if chosen:
        return chosen
    fallback = []
    for name in order_metrics(names, results.metrics_info):
        info = metric_info(name, results.metrics_info)
        if info.better != "none" and not info.runtime:
            fallback.append((name, name.replace("_", " ")))
    return fallback[:2]


def honest_statements(results):
    """For each case and headline metric, one sentence saying which variant is better, with numbers,
    e.g. "plain_music beats paper on open_space: p95 absolute error 1.20 vs 3.40 deg"."""
    statements = []
    for case in results.case_names:
        variants = results.variants_of(case)
        for metric, words in headline_metrics(results):
            info = metric_info(metric, results.metrics_info)
            unit = info.unit_label()
            unit_text = f" {unit}" if unit else ""
            values = [(v, headline(results.entry(case, v), info)) for v in variants]
            present = [(v, x) for v, x in values if x is not None]
            absent = [v for v, x in values if x is None]
            if len(variants) < 2:
                if present:
                    v, x = present[0]
                    statements.append(Statement(case, metric, None,
                                                f"Only {v} ran on {case}: {words} {info.fmt(x)}{unit_text}."))
                continue
            if len(present) < 2:
                statements.append(Statement(case, metric, None,
                                            f"No comparison on {case} for {words}: no value for "
                                            f"{', '.join(absent)}."))
                continue
            reverse = info.better == "higher"
            ranked = sorted(present, key=lambda vx: vx[1], reverse=reverse)
            best_v, best_x = ranked[0]
            second_v, second_x = ranked[1]
            tol = 1e-9 * max(1.0, abs(best_x))
            if abs(best_x - second_x) <= tol:
                tied = [v for v, x in ranked if abs(x - best_x) <= tol]
                text = (f"{' and '.join(tied)} tie on {case}: {words} "
                        f"{' vs '.join(info.fmt(x) for _, x in ranked)}{unit_text}.")
                if absent:
                    text += f" No value for {', '.join(absent)}."
                statements.append(Statement(case, metric, None, text))
                continue
            note = _ci_note(results, case, best_v, second_v, metric)
            if len(ranked) == 2:
                text = (f"{best_v} beats {second_v} on {case}: {words} {info.fmt(best_x)} vs "
                        f"{info.fmt(second_x)}{unit_text}{note}.")
            else:
                others = ", ".join(f"{v} {info.fmt(x)}" for v, x in ranked[1:])
                text = (f"{best_v} is best on {case}: {words} {info.fmt(best_x)}{unit_text}, vs {others}"
                        f"{unit_text}{note.replace('CIs', 'CIs of the best two')}.")
            if absent:
                text += f" No value for {', '.join(absent)}."
            statements.append(Statement(case, metric, best_v, text))
    return statements


def fmt_ratio(value):
    return "\u2014" if value is None else f"{value:.2f}"


__all__ = ["metric_tables", "paper_comparison", "honest_statements", "load_paper_values",
           "default_paper_values_path", "fmt_number", "fmt_ratio", "headline_metrics"]
