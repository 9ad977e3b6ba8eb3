"""Metric metadata (unit, better direction, description) and number formatting.

summary.json's `metrics_info` is authoritative; the table below only fills gaps for the AoA family
so that an older or partial summary still shows units and arrows. Unknown metrics get no unit and no
direction and still appear in the tables.
"""

import math
from dataclasses import dataclass

# Display order of the AoA family (others follow alphabetically, runtime metrics last).
AOA_METRICS = (
    "aoa_error_mean_deg", "aoa_error_std_deg", "aoa_abs_error_mean_deg", "aoa_abs_error_median_deg",
    "aoa_abs_error_p95_deg", "aoa_rmse_deg", "aoa_outlier_rate", "aoa_valid_rate", "aoa_crb_deg",
    "aoa_rmse_over_crb", "aoa_bias_floor_mean_deg", "aoa_bias_floor_max_deg", "aoa_snapshots",
    "aoa_snapshot_snr_db", "aoa_estimates", "runtime_aoa_p50_ms", "runtime_aoa_p95_ms",
    "runtime_aoa_max_ms", "aoa_realtime_factor",
)

# Display order of the tracking family (tracking_metrics.h), shown first where a run reports it.
TRACKING_METRICS = (
    "leader_id_accuracy", "wrong_lock_events", "wrong_lock_time_s", "recovery_time_s", "leader_pos_rmse_m",
    "track_loss_rate", "time_to_lock_s", "nees_mean",
)

_FALLBACK_INFO = {
    "aoa_error_mean_deg": ("deg", "none", "mean signed bearing error (filtered - true)"),
    "aoa_error_std_deg": ("deg", "lower", "standard deviation of the signed bearing error"),
    "aoa_abs_error_mean_deg": ("deg", "lower", "mean absolute bearing error"),
    "aoa_abs_error_median_deg": ("deg", "lower", "median absolute bearing error"),
    "aoa_abs_error_p95_deg": ("deg", "lower", "95th percentile of the absolute bearing error"),
    "aoa_rmse_deg": ("deg", "lower", "root mean square bearing error"),
    "aoa_outlier_rate": ("fraction", "lower", "fraction of estimates with |error| > 20 deg"),
    "aoa_valid_rate": ("fraction", "higher", "fraction of cycles that produced a valid estimate"),
    "aoa_crb_deg": ("deg", "none", "square root of the Cramer-Rao bound of the configuration"),
    "aoa_rmse_over_crb": ("ratio", "lower", "RMSE divided by sqrt(CRB) (1 = efficient)"),
    "aoa_bias_floor_mean_deg": ("deg", "lower", "mean |error| without noise over the full circle"),
    "aoa_bias_floor_max_deg": ("deg", "lower", "max |error| without noise over the full circle"),
    "aoa_snapshots": ("count", "none", "effective snapshot count T per estimate"),
    "aoa_snapshot_snr_db": ("dB", "none", "per-element SNR of one effective snapshot"),
    "aoa_estimates": ("count", "none", "number of estimates"),
    "runtime_aoa_p50_ms": ("ms", "lower", "median CPU time per estimator call"),
    "runtime_aoa_p95_ms": ("ms", "lower", "95th percentile CPU time per estimator call"),
    "runtime_aoa_max_ms": ("ms", "lower", "max CPU time per estimator call"),
    "aoa_realtime_factor": ("x", "higher", "signal seconds processed per CPU second (> 1: faster than real time)"),
}

ARROWS = {"lower": "\u2193", "higher": "\u2191", "none": ""}


@dataclass(frozen=True)
class MetricInfo:
    """What the report knows about one metric."""

    name: str
    unit: str
    better: str  # "lower" | "higher" | "none"
    description: str
    runtime: bool
    aggregation: str = "mean"  # how per-seed values combine into the headline: mean|median|max|min|sum

    @property
    def arrow(self):
        return ARROWS.get(self.better, "")

    @property
    def is_rate(self):
        """A share of events in [0, 1]: the registry's unit "fraction" (shown as such, like everywhere)."""
        return self.unit == "fraction"

    def unit_label(self):
        """Unit as shown in a table: the registry's unit, none for counts."""
        return "" if self.unit in ("1", "count") else self.unit

    def fmt(self, value):
        """Format a value in this metric's unit."""
        if value is None:
            return "\u2014"
        return fmt_number(value)


def metric_info(name, metrics_info):
    """MetricInfo for `name` from summary.json's metrics_info, falling back to the built-in table."""
    given = metrics_info.get(name) if isinstance(metrics_info, dict) else None
    given = given if isinstance(given, dict) else {}
    unit, better, description = _FALLBACK_INFO.get(name, ("", "none", ""))
    unit = given.get("unit", unit)
    better = given.get("better", better)
    if better not in ("lower", "higher", "none"):
        better = "none"
    description = given.get("description", description)
    runtime = given.get("runtime", name.startswith("runtime_") or name.endswith("realtime_factor"))
    aggregation = given.get("aggregation", "mean")
    if aggregation not in ("mean", "median", "max", "min", "sum"):
        aggregation = "mean"
    return MetricInfo(name, str(unit or ""), better, str(description or ""), bool(runtime), aggregation)


def headline(entry, info):
    """The single number of `entry` (a CaseResult) for a metric under its aggregation, or None."""
    if info.aggregation == "sum":
        mean = entry.stat(info.name, "mean")
        n = (entry.metrics.get(info.name) or {}).get("n")
        return None if mean is None or not isinstance(n, int) else mean * n
    return entry.stat(info.name, info.aggregation)


def order_metrics(names, metrics_info):
    """Display order: the tracking family, then the AoA family, each in its fixed order, then others
    alphabetically; runtime last."""
    families = (TRACKING_METRICS, AOA_METRICS)

    def key(name):
        info = metric_info(name, metrics_info)
        for group, family in enumerate(families):
            if name in family:
                return (1 if info.runtime else 0, group, family.index(name), name)
        return (1 if info.runtime else 0, len(families), 0, name)

    return sorted(set(names), key=key)


def fmt_number(value):
    """Three significant digits without scientific notation for everyday magnitudes."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "\u2014"
    a = abs(value)
    if a == 0:
        return "0"
    if a < 1e6 and float(value).is_integer():
        return str(int(value))
    if a >= 1e6 or a < 1e-3:
        return f"{value:.2e}"
    if a >= 100:
        return f"{value:.0f}" if a >= 1000 else f"{value:.1f}"
    if a >= 10:
        return f"{value:.1f}"
    if a >= 1:
        return f"{value:.2f}"
    if a >= 0.1:
        return f"{value:.3f}"
    if a >= 0.01:
        return f"{value:.4f}"
    return f"{value:.5f}"


def better_of(values, better, rel_tol=1e-9):
    """Indices of the best values (ties share) under direction `better`; [] without a direction
    or with fewer than two comparable values."""
    if better not in ("lower", "higher"):
        return []
    present = [(i, v) for i, v in enumerate(values) if v is not None]
    if len(present) < 2:
        return []
    pick = min if better == "lower" else max
    best = pick(v for _, v in present)
    if all(abs(v - best) <= rel_tol * max(1.0, abs(best)) for _, v in present):
        return []  # everybody ties: nothing to bold
    return [i for i, v in present if abs(v - best) <= rel_tol * max(1.0, abs(best))]
