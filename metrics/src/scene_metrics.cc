#include "leash/metrics/scene_metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace leash::metrics {

bool insideImage(const CameraInfo& cam, const Pose2& X_WR, const Eigen::Vector3d& p_W) {
  const Pose3 X_CW = (X_WR.toPose3() * cam.X_RC).inverse();
  const Eigen::Vector3d p_C = X_CW * p_W;
  if (p_C.z() <= 1e-3 || p_C.z() > cam.max_range_m) return false;
  const double u = cam.intrinsics.fx * p_C.x() / p_C.z() + cam.intrinsics.cx;
  const double v = cam.intrinsics.fy * p_C.y() / p_C.z() + cam.intrinsics.cy;
  return u >= -0.5 && v >= -0.5 && u <= cam.intrinsics.width - 0.5 && v <= cam.intrinsics.height - 0.5;
}

void TruthHistory::add(const GroundTruth& truth) {
  states_.push_back(truth);
  if (states_.size() > steps_) states_.pop_front();
}

const GroundTruth* TruthHistory::at(TimeNs t) const {
  for (auto it = states_.rbegin(); it != states_.rend(); ++it)
    if (it->t_ns == t) return &*it;
  return nullptr;
}

std::optional<double> beaconBearingA(const GroundTruth& truth, const Pose3& X_RA) {
  if (truth.leader_id < 0) return std::nullopt;
  const Eigen::Vector3d p_A = (truth.X_WR.toPose3() * X_RA).inverse() * truth.p_W_beacon;
  return std::atan2(p_A.y(), p_A.x());
}

SceneStatistics::SceneStatistics(const SensorSuite& suite, std::size_t history_steps)
    : suite_(suite), history_(history_steps) {}

std::size_t SceneStatistics::historyStepsFor(const SensorSuite& suite, TimeNs step_ns) {
  if (step_ns <= 0)
    throw std::invalid_argument("SceneStatistics::historyStepsFor: step_ns must be > 0, got " + std::to_string(step_ns));
  TimeNs latency = suite.odometry_latency_ns;
  if (suite.has_lidar) latency = std::max(latency, suite.lidar.latency_ns);
  if (suite.has_aoa) latency = std::max(latency, suite.aoa.latency_ns);
  for (const auto& c : suite.cameras) latency = std::max({latency, c.latency_ns, c.has_detector ? c.detector_latency_ns : 0});
  return static_cast<std::size_t>(latency / step_ns + (latency % step_ns != 0 ? 1 : 0)) + 2;
}

void SceneStatistics::addStep(const GroundTruth& g, const SensorFrame& f) {
  history_.add(g);
  if (have_prev_) path_m_ += std::hypot(g.X_WR.x - prev_.x, g.X_WR.y - prev_.y);
  prev_ = g.X_WR;
  have_prev_ = true;
  if (g.collision_static && !in_static_) ++collisions_static_;
  if (g.collision_people && !in_people_) ++collisions_people_;
  in_static_ = g.collision_static;
  in_people_ = g.collision_people;
  min_static_ = std::min(min_static_, g.clearance_static_m);
  min_people_ = std::min(min_people_, g.clearance_people_m);
  people_max_ = std::max(people_max_, static_cast<int>(g.people.size()));
  for (const auto& person : g.people)
    if (person.is_leader) {
      leader_dist_sum_ += std::hypot(person.p_W.x() - g.X_WR.x, person.p_W.y() - g.X_WR.y);
      ++leader_dist_n_;
    }

  for (const auto& scan : f.lidar) {
    for (const auto& pt : scan.points) valid_returns_ += pt.valid ? 1 : 0;
    firings_ += scan.points.size();
  }
  for (const auto& det : f.detections) {
    ++images_;
    const GroundTruth* at = history_.at(det.t_ns);
    bool leader_seen = false;
    for (const auto& d : det.detections) {
      if (d.truth_id < 0) ++false_;
      else ++true_;
      if (at && d.truth_id >= 0 && d.truth_id == at->leader_id) leader_seen = true;
    }
    if (!at || at->leader_id < 0 || det.camera < 0 || static_cast<std::size_t>(det.camera) >= suite_.cameras.size())
      continue;
    for (const auto& person : at->people) {
      if (!person.is_leader) continue;
      const Eigen::Vector3d centre(person.p_W.x(), person.p_W.y(), 0.5 * person.height_m);
      if (insideImage(suite_.cameras[static_cast<std::size_t>(det.camera)], at->X_WR, centre)) {
        ++leader_in_view_;
        if (leader_seen) ++leader_detected_;
      }
    }
  }
}

std::vector<std::pair<std::string, double>> SceneStatistics::toNamedValues() const {
  std::vector<std::pair<std::string, double>> m;
  m.emplace_back("collisions_static", collisions_static_);
  m.emplace_back("collisions_people", collisions_people_);
  if (std::isfinite(min_static_)) m.emplace_back("min_clearance_static_m", min_static_);
  if (std::isfinite(min_people_)) m.emplace_back("min_clearance_people_m", min_people_);
  m.emplace_back("path_length_m", path_m_);
  m.emplace_back("sim_people_max", people_max_);
  if (leader_dist_n_ > 0) m.emplace_back("sim_leader_distance_mean_m", leader_dist_sum_ / leader_dist_n_);
  if (firings_ > 0) m.emplace_back("sim_lidar_valid_rate", static_cast<double>(valid_returns_) / firings_);
  if (images_ > 0) {
    m.emplace_back("sim_detections_true_per_frame", static_cast<double>(true_) / images_);
    m.emplace_back("sim_detections_false_per_frame", static_cast<double>(false_) / images_);
  }
  if (leader_in_view_ > 0)
    m.emplace_back("sim_leader_detected_rate", static_cast<double>(leader_detected_) / leader_in_view_);
  return m;
}

std::vector<std::string> SceneStatistics::names() {
  return {"collisions_static",
          "collisions_people",
          "min_clearance_static_m",
          "min_clearance_people_m",
          "path_length_m",
          "sim_people_max",
          "sim_leader_distance_mean_m",
          "sim_lidar_valid_rate",
          "sim_detections_true_per_frame",
          "sim_detections_false_per_frame",
          "sim_leader_detected_rate"};
}

}  // namespace leash::metrics
