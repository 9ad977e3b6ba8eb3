#pragma once
/// @file registry.h
/// The metric registry: every metric leash reports is registered once with its unit, which direction
/// is an improvement, how per-seed values combine into a headline, and the tolerance a regression
/// gate may allow. `leash list` prints it; the report and the gate read it.
///
/// Naming (DESIGN.md, "Results folder"): snake_case matching ^[a-z][a-z0-9_]*$, family prefix first,
/// unit last (`aoa_abs_error_p95_deg`, `runtime_aoa_p95_ms`); dimensionless rates and ratios carry no
/// unit suffix (`aoa_outlier_rate`, `aoa_rmse_over_crb`).
///
/// Rates (a share of events, in [0, 1]) have the unit kFractionUnit everywhere: in the registry, in
/// summary.json's metrics_info and in the report's tables. Their 95 % interval over seeds is Wilson's
/// (seed_stats.h), which stays inside [0, 1].
///
/// Per-call runtime metrics of a component are not registered one by one: every name
/// `runtime_<component>_{p50,p95,max}_ms` (component snake_case) is known to find(), so a new
/// pipeline or simulator component needs no registration; the component list lives where the
/// timings are measured.

#include <optional>
#include <string>
#include <vector>

namespace leash::metrics {

/// Which direction of a metric's value is an improvement. kNone: not ordered (a configuration
/// property such as the number of snapshots, or a signed bias whose sign carries no preference);
/// a gate does not flag changes of kNone metrics as regressions.
enum class Better { kLower, kHigher, kNone };

/// How the per-seed values of one case combine into the single headline number the report shows
/// and the gate compares: the mean, median, max, min or sum of the seeds' defined values.
enum class Aggregation { kMean, kMedian, kMax, kMin, kSum };

/// One registered metric.
struct MetricInfo {
  std::string name;         ///< snake_case, unit last, e.g. "aoa_abs_error_p95_deg"
  std::string unit;         ///< "deg", "m", "s", "fraction" (rates), "ratio", "ms", "count", "dB", "x", "cores"
  std::string description;  ///< one sentence: what is measured, over what
  std::string family;       ///< "aoa", "runtime", ...
  Better better = Better::kLower;
  Aggregation aggregation = Aggregation::kMean;
  /// Runtime metrics may differ between two identical runs (CPU time); everything else must not.
  bool runtime = false;
  /// Relative tolerance for a regression gate: a headline counts as regressed when it is worse
  /// (in the `better` direction) than the baseline by more than
  /// max(gate_tolerance * |baseline|, gate_abs_tolerance). 0 for both: any worsening counts.
  double gate_tolerance = 0;
  /// Absolute tolerance in the metric's unit, for metrics whose baseline may be 0 (rates); see above.
  double gate_abs_tolerance = 0;
  /// True for a rate: a share in [0, 1] with unit kFractionUnit.
  bool isFraction() const;
};

/// The unit of every rate metric (a share of events in [0, 1]).
inline constexpr const char* kFractionUnit = "fraction";

/// An ordered set of metrics with unique names. Registration order is kept (it is the order
/// `leash list` prints and the report shows).
class MetricRegistry {
 public:
  /// Adds a metric. Throws std::invalid_argument with the message
  /// `metric "NAME" is already registered` on a duplicate name, and
  /// `metric name "NAME" is not snake_case (expected ^[a-z][a-z0-9_]*$)` on a bad name.
  void add(MetricInfo info);
  /// The metric called `name`: a registered one, or a per-component runtime metric
  /// (componentRuntimeMetric); nullopt if neither.
  std::optional<MetricInfo> find(const std::string& name) const;
  /// Every registered metric, in registration order.
  const std::vector<MetricInfo>& all() const { return metrics_; }

 private:
  std::vector<MetricInfo> metrics_;
};

/// True if `name` matches ^[a-z][a-z0-9_]*$ (the schema's pattern for metric names).
bool isSnakeCaseName(const std::string& name);

/// Registers the AoA accuracy family (family "aoa"): the error statistics of aoa_metrics.h, the
/// Cramer-Rao bound of the configuration and the estimator's noise-free bias floor.
void registerAoaMetrics(MetricRegistry& registry);
/// Registers the runtime family's single values (family "runtime", all `runtime = true`): the AoA
/// estimator's real-time factor. Per-call times come from componentRuntimeMetric.
void registerRuntimeMetrics(MetricRegistry& registry);
/// The per-call runtime metric `name` if it is `runtime_<component>_{p50,p95,max}_ms` with a snake_case
/// component (thread CPU time per call of that component; family "runtime"), else nullopt.
std::optional<MetricInfo> componentRuntimeMetric(const std::string& name);
/// What `leash list` prints for the per-component runtime pattern (one line).
std::string componentRuntimePattern();
/// Registers what the `scene` experiment kind measures besides per-call component times: the
/// simulator's realtime_factor, the footprint's
/// collisions and clearances (family "navigation", the names the navigation experiments use too),
/// and descriptive scene statistics (family "sim", not ordered).
void registerSimMetrics(MetricRegistry& registry);
/// Registers what the `follow` experiment kind measures besides the sim and AoA families
/// (follow_metrics.h): set-point distance and bearing errors, time out of range, success, the share of
/// AoA cycles within the fusion gate, and the pipeline's CPU use (runtime_pipeline_cores).
void registerFollowMetrics(MetricRegistry& registry);
/// Registers the leader-tracking family (family "tracking", tracking_metrics.h): identity accuracy,
/// wrong locks and recovery, position error, track loss, time to lock and NEES. The tracker's per-update
/// runtime is runtime_tracker_{p50,p95,max}_ms (componentRuntimeMetric).
void registerTrackingMetrics(MetricRegistry& registry);
/// A registry holding every family above.
MetricRegistry defaultRegistry();

/// "lower", "higher", "none".
std::string toString(Better better);
/// "mean", "median", "max", "min", "sum".
std::string toString(Aggregation aggregation);

}  // namespace leash::metrics
