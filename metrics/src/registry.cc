#include "leash/metrics/registry.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace leash::metrics {

bool isSnakeCaseName(const std::string& name) {
  if (name.empty() || name[0] < 'a' || name[0] > 'z') return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) return false;
  }
  return true;
}

void MetricRegistry::add(MetricInfo info) {
  if (!isSnakeCaseName(info.name)) {
    throw std::invalid_argument("metric name \"" + info.name + "\" is not snake_case (expected ^[a-z][a-z0-9_]*$)");
  }
  if (std::any_of(metrics_.begin(), metrics_.end(), [&](const MetricInfo& m) { return m.name == info.name; })) {
    throw std::invalid_argument("metric \"" + info.name + "\" is already registered");
  }
  metrics_.push_back(std::move(info));
}

std::optional<MetricInfo> MetricRegistry::find(const std::string& name) const {
  for (const MetricInfo& m : metrics_) {
    if (m.name == name) return m;
  }
  return componentRuntimeMetric(name);
}

bool MetricInfo::isFraction() const { return unit == kFractionUnit; }

namespace {

MetricInfo aoa(std::string name, std::string unit, std::string description, Better better,
               Aggregation aggregation, double gate_tolerance, double gate_abs_tolerance) {
  MetricInfo m;
  m.name = std::move(name);
  m.unit = std::move(unit);
  m.description = std::move(description);
  m.family = "aoa";
  m.better = better;
  m.aggregation = aggregation;
  m.gate_tolerance = gate_tolerance;
  m.gate_abs_tolerance = gate_abs_tolerance;
  return m;
}

}  // namespace

// Gate tolerances: accuracy statistics of a finite number of noisy estimates move by a few percent
// between algorithm versions without a real change, so 10 % relative (and 0.05 deg absolute, below
// which differences are numerical) is flagged; tail statistics (p95, rmse, std) are noisier: 15 %.
// Rates get an absolute allowance of one percentage point since their baseline is often 0.
// Deterministic quantities (bound, bias floor) get a tight 1 %: they change only when the
// configuration or the algorithm changes.
void registerAoaMetrics(MetricRegistry& r) {
  using B = Better;
  using A = Aggregation;
  r.add(aoa("aoa_error_mean_deg", "deg",
            "mean signed bearing error wrap(estimate - truth) in [-180, 180) deg over the valid estimates",
            B::kNone, A::kMean, 0, 0));
  r.add(aoa("aoa_error_std_deg", "deg", "sample standard deviation (n - 1) of the signed bearing error",
            B::kLower, A::kMean, 0.15, 0.05));
  r.add(aoa("aoa_abs_error_mean_deg", "deg", "mean absolute bearing error over the valid estimates",
            B::kLower, A::kMean, 0.10, 0.05));
  r.add(aoa("aoa_abs_error_median_deg", "deg", "median absolute bearing error over the valid estimates",
            B::kLower, A::kMean, 0.10, 0.05));
  r.add(aoa("aoa_abs_error_p95_deg", "deg",
            "95th percentile (linear interpolation) of the absolute bearing error", B::kLower, A::kMean, 0.15, 0.05));
  r.add(aoa("aoa_rmse_deg", "deg", "root mean square of the wrapped bearing error over the valid estimates",
            B::kLower, A::kMean, 0.15, 0.05));
  r.add(aoa("aoa_outlier_rate", kFractionUnit, "share of valid estimates with absolute error above the outlier threshold (default 20 deg)",
            B::kLower, A::kMean, 0.25, 0.01));
  r.add(aoa("aoa_valid_rate", kFractionUnit, "share of estimates for which the estimator returned a bearing",
            B::kHigher, A::kMean, 0.02, 0.01));
  r.add(aoa("aoa_candidate_hit_rate", kFractionUnit,
            "share of scored estimates with the true bearing within 10 deg of any of the estimator's bearing "
            "candidates (its spectrum's strongest separated peaks; raw, no median filter)",
            B::kHigher, A::kMean, 0.02, 0.01));
  r.add(aoa("aoa_elevation_abs_error_mean_deg", "deg",
            "mean of ||estimated elevation| - |true elevation|| over the estimates of an estimator that reports an "
            "elevation (a planar ring cannot tell above from below)",
            B::kLower, A::kMean, 0.10, 0.05));
  r.add(aoa("aoa_elevation_abs_error_p95_deg", "deg",
            "95th percentile (linear interpolation) of ||estimated elevation| - |true elevation||", B::kLower,
            A::kMean, 0.15, 0.05));
  r.add(aoa("aoa_crb_deg", "deg",
            "square root of the noise-only deterministic Cramer-Rao bound of one estimate (ideal coherent UCA, "
            "in-plane source, no multipath; aoa_snapshots effective snapshots at aoa_snapshot_snr_db); reported only "
            "for scenarios that model nothing else",
            B::kNone, A::kMean, 0, 0));
  r.add(aoa("aoa_rmse_over_crb", "ratio",
            "aoa_rmse_deg divided by aoa_crb_deg (1 = efficient estimator); only where aoa_crb_deg is reported",
            B::kLower, A::kMean, 0.15, 0));
  r.add(aoa("aoa_bias_floor_mean_deg", "deg",
            "mean absolute error of noise-free estimates over the full circle of true bearings", B::kLower,
            A::kMean, 0.01, 0.01));
  r.add(aoa("aoa_bias_floor_max_deg", "deg",
            "maximum absolute error of noise-free estimates over the full circle of true bearings", B::kLower,
            A::kMax, 0.01, 0.01));
  r.add(aoa("aoa_snapshots", "count", "effective snapshots T per estimate used in the bound", B::kNone,
            A::kMean, 0, 0));
  r.add(aoa("aoa_snapshot_snr_db", "dB",
            "per-element SNR of one effective (reference-product, sub-block averaged) snapshot used in the bound",
            B::kNone, A::kMean, 0, 0));
  r.add(aoa("aoa_estimates", "count", "number of bearing estimates requested (valid or not); sum over seeds",
            B::kNone, A::kSum, 0, 0));
}

std::optional<MetricInfo> componentRuntimeMetric(const std::string& name) {
  // CPU time on a shared machine varies by tens of percent run to run: 50 % relative, and 0.05 ms
  // absolute below which timer resolution and cache effects dominate. The median over seeds is
  // the headline for percentiles (robust to one disturbed run); max is the max over seeds.
  const struct {
    const char* suffix;
    const char* what;
    Aggregation aggregation;
  } stats[] = {{"_p50_ms", "median", Aggregation::kMedian},
               {"_p95_ms", "95th percentile", Aggregation::kMedian},
               {"_max_ms", "maximum", Aggregation::kMax}};
  const std::string prefix = "runtime_";
  if (name.compare(0, prefix.size(), prefix) != 0 || !isSnakeCaseName(name)) return std::nullopt;
  for (const auto& s : stats) {
    const std::string suffix = s.suffix;
    if (name.size() <= prefix.size() + suffix.size() ||
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    const std::string component = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
    if (!isSnakeCaseName(component) || component.back() == '_') return std::nullopt;
    MetricInfo m;
    m.name = name;
    m.unit = "ms";
    m.description = std::string(s.what) + " thread CPU time per " + component + " call";
    m.family = "runtime";
    m.better = Better::kLower;
    m.aggregation = s.aggregation;
    m.runtime = true;
    m.gate_tolerance = 0.5;
    m.gate_abs_tolerance = 0.05;
    return m;
  }
  return std::nullopt;
}

std::string componentRuntimePattern() {
  return "runtime_<component>_{p50,p95,max}_ms: median / 95th percentile / maximum thread CPU time per call of "
         "one component (aoa, physics, lidar, depth, detector, rf, ...), lower is better; headline median over "
         "seeds (max for _max_ms) [runtime]";
}

void registerRuntimeMetrics(MetricRegistry& r) {
  MetricInfo m;
  m.name = "aoa_realtime_factor";
  m.unit = "x";
  m.description = "recorded signal seconds processed per CPU second of the AoA estimator (> 1: faster than real time)";
  m.family = "runtime";
  m.better = Better::kHigher;
  m.aggregation = Aggregation::kMedian;
  m.runtime = true;
  m.gate_tolerance = 0.5;
  r.add(std::move(m));
}

namespace {
/// Registers one metric from its fields (the sim and follow families share this form).
void addMetric(MetricRegistry& r, const char* name, const char* unit, const char* description, const char* family,
               Better better, Aggregation aggregation, bool runtime, double tolerance, double abs_tolerance) {
  MetricInfo m;
  m.name = name;
  m.unit = unit;
  m.description = description;
  m.family = family;
  m.better = better;
  m.aggregation = aggregation;
  m.runtime = runtime;
  m.gate_tolerance = tolerance;
  m.gate_abs_tolerance = abs_tolerance;
  r.add(std::move(m));
}
}  // namespace

void registerSimMetrics(MetricRegistry& r) {
  auto add = [&r](auto&&... args) { addMetric(r, args...); };
  add("realtime_factor", "x",
      "simulated seconds per CPU second of the closed loop on one core: the whole simulator (physics, people, every "
      "sensor) and, in follow runs, the pipeline",
      "runtime",
      Better::kHigher, Aggregation::kMedian, true, 0.5, 0);
  add("runtime_sim_step_mean_ms", "ms", "mean thread CPU time per physics step of the whole simulator", "runtime",
      Better::kLower, Aggregation::kMedian, true, 0.5, 0.01);
  add("collisions_static", "count",
      "times the robot footprint starts overlapping a static obstacle (FCL, surface to surface)", "navigation",
      Better::kLower, Aggregation::kMean, false, 0, 0.5);
  add("collisions_people", "count", "times the robot footprint starts overlapping a person (FCL)", "navigation",
      Better::kLower, Aggregation::kMean, false, 0, 0.5);
  add("min_clearance_static_m", "m",
      "smallest surface-to-surface distance between the footprint and any static obstacle over the episode",
      "navigation", Better::kHigher, Aggregation::kMin, false, 0.1, 0.02);
  add("min_clearance_people_m", "m",
      "smallest surface-to-surface distance between the footprint and any person over the episode", "navigation",
      Better::kHigher, Aggregation::kMin, false, 0.1, 0.02);
  add("path_length_m", "m", "length of the robot's true path (horizontal, base centre); shorter is better at equal success",
      "navigation", Better::kLower, Aggregation::kMean, false, 0.1, 0.2);
  add("sim_people_max", "count", "largest number of people present at once", "sim", Better::kNone, Aggregation::kMax,
      false, 0, 0);
  add("sim_leader_distance_mean_m", "m", "mean horizontal distance from the robot to the leader", "sim",
      Better::kNone, Aggregation::kMean, false, 0, 0);
  add("sim_lidar_valid_rate", kFractionUnit, "fraction of LiDAR firings with a return within range", "sim", Better::kNone,
      Aggregation::kMean, false, 0, 0);
  add("sim_detections_true_per_frame", "count", "person detections drawn from a real person, per camera image", "sim",
      Better::kNone, Aggregation::kMean, false, 0, 0);
  add("sim_detections_false_per_frame", "count", "false-positive person detections per camera image", "sim",
      Better::kNone, Aggregation::kMean, false, 0, 0);
  add("sim_leader_detected_rate", kFractionUnit,
      "fraction of camera images whose detections include the leader, over the images the leader is inside the "
      "image and range of",
      "sim", Better::kNone, Aggregation::kMean, false, 0, 0);
}

void registerFollowMetrics(MetricRegistry& r) {
  auto add = [&r](auto&&... args) { addMetric(r, args...); };
  add("follow_distance_error_mean_m", "m",
      "mean over the episode of | |robot - leader| - set distance | (true positions, horizontal)", "following",
      Better::kLower, Aggregation::kMean, false, 0.1, 0.05);
  add("follow_bearing_error_mean_deg", "deg",
      "mean over the episode of the angle between the leader-to-robot direction and the set-point's direction "
      "(set angle from the leader's true heading)",
      "following", Better::kLower, Aggregation::kMean, false, 0.1, 2.0);
  add("leader_out_of_range_time_s", "s", "time the leader was further from the robot than the out-of-range distance",
      "following", Better::kLower, Aggregation::kMean, false, 0.1, 0.5);
  add("follow_goal_distance_final_m", "m", "distance of the robot from the true set point at the end of the episode",
      "following", Better::kLower, Aggregation::kMean, false, 0.1, 0.1);
  add("success", kFractionUnit,
      "1 if the robot touched nothing and ended within the success radius (3 m) of the true set point, else 0; "
      "the mean over seeds is the success rate",
      "following", Better::kHigher, Aggregation::kMean, false, 0, 0.05);
  add("stuck_time_s", "s",
      "time the robot moved slower than the stuck speed (0.05 m/s) while the true set point was farther than the stuck "
      "distance (0.5 m)",
      "navigation", Better::kLower, Aggregation::kMean, false, 0.1, 0.5);
  add("intimate_time_s", "s",
      "time a bystander (a person other than the leader) was within the intimate distance (0.45 m) of the robot "
      "footprint, surface to surface",
      "navigation", Better::kLower, Aggregation::kMean, false, 0.1, 0.2);
  add("jerk_rms", "m/s^3",
      "root mean square of the robot's planar jerk, from its true velocity sampled every jerk period (0.1 s) "
      "(second difference)",
      "navigation", Better::kLower, Aggregation::kMean, false, 0.15, 0.05);
  add("aoa_in_gate_rate", kFractionUnit,
      "share of the AoA cycles the pipeline used whose bearing lies within the fusion gate (20 deg) of the beacon's "
      "true bearing in the array frame",
      "aoa", Better::kHigher, Aggregation::kMean, false, 0, 0.02);
  add("runtime_pipeline_cores", "cores",
      "CPU seconds of the whole pipeline (tracker, set-point, planner, message handling) per simulated second",
      "runtime", Better::kLower, Aggregation::kMedian, true, 0.5, 0.005);
  add("obstacle_cells_mean", "count",
      "static-obstacle cells the planner received from its map per planner call, mean over the calls (planners with "
      "a map only): the multi-resolution query's economy against the flat one",
      "navigation", Better::kLower, Aggregation::kMean, false, 0.1, 1);
  add("runtime_navigation_cores", "cores",
      "CPU seconds of the local planner's calls per simulated second: mapping and planning together (a planner with "
      "a map integrates the depth images and lifts the people's boxes inside its calls; the paper's 2.5 cores)",
      "runtime", Better::kLower, Aggregation::kMedian, true, 0.5, 0.005);
}

// Tracking tolerances: identity and loss shares move by a few updates between versions without a real
// change (two percentage points); wrong locks are rare counts (half an event over seeds); times and
// errors 10-15 % relative with an absolute floor of a few updates (0.3 s) or centimetres.
void registerTrackingMetrics(MetricRegistry& r) {
  auto add = [&r](auto&&... args) { addMetric(r, args...); };
  add("leader_id_accuracy", kFractionUnit,
      "share of the tracker updates from the first lock on whose estimate is on the true leader (within the identity "
      "radius, 1 m, and nearer to the leader than to anyone else); an update without a position is a miss; 0 if the "
      "tracker never locks",
      "tracking", Better::kHigher, Aggregation::kMean, false, 0, 0.02);
  add("wrong_lock_events", "count",
      "stretches after the first lock between updates on the leader holding at least 0.5 s of updates on someone else "
      "(one that never recovers counts)",
      "tracking", Better::kLower, Aggregation::kMean, false, 0, 0.5);
  add("wrong_lock_time_s", "s", "time the estimate was on a person other than the leader, from the first lock on",
      "tracking", Better::kLower, Aggregation::kMean, false, 0.15, 0.3);
  add("recovery_time_s", "s",
      "mean over the wrong locks of the time from the first update on someone else to the next update on the leader "
      "(the rest of the episode if it never recovers); absent without a wrong lock",
      "tracking", Better::kLower, Aggregation::kMean, false, 0.15, 0.3);
  add("leader_pos_rmse_m", "m",
      "root mean square horizontal distance between the estimated and the true leader position over the updates "
      "with a position, from the first lock on",
      "tracking", Better::kLower, Aggregation::kMean, false, 0.1, 0.02);
  add("track_loss_rate", kFractionUnit,
      "share of the tracker updates from the first lock on in which the tracker was not locked or had no position",
      "tracking", Better::kLower, Aggregation::kMean, false, 0, 0.02);
  add("time_to_lock_s", "s",
      "time from the tracker's first update to its first update in state locked (the whole episode if it never "
      "locks)",
      "tracking", Better::kLower, Aggregation::kMean, false, 0.15, 0.3);
  add("nees_mean", "ratio",
      "mean normalised estimation error squared of (position, velocity) against the truth with the tracker's "
      "covariance, over the updates from the first lock on with a positive-definite covariance (4 dof: a "
      "consistent filter averages 4)",
      "tracking", Better::kNone, Aggregation::kMean, false, 0, 0);
  // Without ground truth (a recording): the tracker's own tracks (TrackSegments).
  add("track_count", "count",
      "runs without ground truth: the number of tracks, maximal runs of tracker updates in state locked (a "
      "single-leader tracker starts a new one at each new lock)",
      "tracking", Better::kNone, Aggregation::kMean, false, 0.15, 1);
  add("track_length_mean_s", "s", "runs without ground truth: mean duration of a track (updates times the period)",
      "tracking", Better::kHigher, Aggregation::kMean, false, 0.15, 0.3);
  add("track_length_max_s", "s", "runs without ground truth: duration of the longest track", "tracking",
      Better::kHigher, Aggregation::kMean, false, 0.15, 0.3);
  add("track_path_max_m", "m",
      "runs without ground truth: the largest path length of a track (how far the person it followed walked, in the "
      "odometry frame)",
      "tracking", Better::kNone, Aggregation::kMean, false, 0.15, 0.3);
  add("locked_time_rate", kFractionUnit, "runs without ground truth: share of the tracker updates in state locked",
      "tracking", Better::kHigher, Aggregation::kMean, false, 0, 0.02);
}

MetricRegistry defaultRegistry() {
  MetricRegistry r;
  registerAoaMetrics(r);
  registerRuntimeMetrics(r);
  registerSimMetrics(r);
  registerFollowMetrics(r);
  registerTrackingMetrics(r);
  return r;
}

std::string toString(Better better) {
  switch (better) {
    case Better::kLower:
      return "lower";
    case Better::kHigher:
      return "higher";
    case Better::kNone:
      return "none";
  }
  return "none";
}

std::string toString(Aggregation aggregation) {
  switch (aggregation) {
    case Aggregation::kMean:
      return "mean";
    case Aggregation::kMedian:
      return "median";
    case Aggregation::kMax:
      return "max";
    case Aggregation::kMin:
      return "min";
    case Aggregation::kSum:
      return "sum";
  }
  return "mean";
}

}  // namespace leash::metrics
