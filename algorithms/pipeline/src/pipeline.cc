#include "leash/pipeline/pipeline.h"

#include <cmath>

#include "leash/core/stopwatch.h"

namespace leash::pipeline {
namespace {

// Nominal time of call k of a component running at `rate_hz` [ns] (as the simulator schedules sensors).
TimeNs dueNs(std::int64_t k, double rate_hz) {
  return static_cast<TimeNs>(std::llround(static_cast<double>(k) * 1e9 / rate_hz));
}

template <class T>
void appendAll(const std::vector<T>& from, std::vector<T>& to) {
  to.insert(to.end(), from.begin(), from.end());
}

}  // namespace

void appendScrubbed(const SensorFrame& from, SensorFrame& to) {
  SensorFrame copy;
  appendAll(from.lidar, copy.lidar);
  appendAll(from.detections, copy.detections);
  scrubTruth(copy);
  appendAll(from.odometry, to.odometry);
  for (auto& scan : copy.lidar) to.lidar.push_back(std::move(scan));
  appendAll(from.depth, to.depth);
  for (auto& det : copy.detections) to.detections.push_back(std::move(det));
  appendAll(from.aoa, to.aoa);
}

Pipeline::Pipeline(std::unique_ptr<tracking::LeaderTracker> tracker, std::unique_ptr<navigation::SetPoint> follow,
                   std::unique_ptr<navigation::LocalPlanner> planner, const PipelineRates& rates)
    : tracker_(std::move(tracker)), follow_(std::move(follow)), planner_(std::move(planner)), rates_(rates) {
  rates_.validate();
}

Pipeline::~Pipeline() = default;

const std::vector<tracking::AoaBearing>& Pipeline::bearings() const {
  return tracker_ran_ && tracker_ ? tracker_->lastBearings() : no_bearings_;
}

const VelocityCommand& Pipeline::step(const SensorFrame& frame, const GroundTruth* truth) {
  Stopwatch total;
  const TimeNs t = frame.t_ns;
  tracker_ran_ = planner_ran_ = false;
  if (!frame.odometry.empty()) {
    const Odometry& odo = frame.odometry.back();
    X_OR_ = odo.X_OR;
    v_R_ = {odo.vx_mps, odo.vy_mps, odo.yaw_rate_radps};
  }
  if (tracker_) appendScrubbed(frame, tracker_inbox_);
  if (planner_) appendScrubbed(frame, planner_inbox_);

  if (t >= dueNs(tracker_calls_, rates_.tracker_hz)) {
    while (t >= dueNs(tracker_calls_, rates_.tracker_hz)) ++tracker_calls_;
    if (tracker_) {
      if (truth)
        if (auto* oracle = dynamic_cast<TruthInput*>(tracker_.get())) oracle->setTruth(*truth);
      tracker_inbox_.t_ns = t;
      Stopwatch sw;
      estimate_ = tracker_->update(tracker_inbox_);
      timings_.tracker_s.push_back(sw.elapsedCpuS());
      tracker_inbox_.clear();
      tracker_ran_ = true;
    } else {
      estimate_.t_ns = t;
    }
  }
  if (t >= dueNs(planner_calls_, rates_.planner_hz)) {
    while (t >= dueNs(planner_calls_, rates_.planner_hz)) ++planner_calls_;
    if (follow_) {
      if (truth)
        if (auto* oracle = dynamic_cast<TruthInput*>(follow_.get())) oracle->setTruth(*truth);
      Stopwatch sw;
      goal_ = follow_->goal(estimate_, X_OR_);
      timings_.follow_s.push_back(sw.elapsedCpuS());
    }
    if (planner_) {
      if (truth)
        if (auto* oracle = dynamic_cast<TruthInput*>(planner_.get())) oracle->setTruth(*truth);
      planner_inbox_.t_ns = t;
      const navigation::PlannerInput input{t, X_OR_, v_R_, goal_, estimate_, planner_inbox_};
      Stopwatch sw;
      command_ = planner_->plan(input);
      timings_.planner_s.push_back(sw.elapsedCpuS());
      planner_inbox_.clear();
      planner_ran_ = true;
    }
  }
  timings_.total_s += total.elapsedCpuS();
  return command_;
}

}  // namespace leash::pipeline
