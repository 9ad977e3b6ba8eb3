#include "leash/baselines/tracking/nearest_person.h"

#include <cmath>
#include <map>

namespace leash::baselines::tracking {

using leash::tracking::LeaderEstimate;
using leash::tracking::TrackState;

namespace {
constexpr std::size_t kMaxScans = 6;
}

NearestPersonTracker::NearestPersonTracker(const NearestPersonParams& params, const SensorSuite& suite)
    : p_(params), suite_(suite) {
  p_.validate();
}

LeaderEstimate NearestPersonTracker::update(const SensorFrame& m) {
  for (const Odometry& o : m.odometry) poses_.add(o);
  if (suite_.has_lidar)
    for (const LidarScan& s : m.lidar) {
      if (!scans_.empty() && s.t_ns <= scans_.back().t_ns) continue;
      const auto X_OR = poses_.at(s.t_ns);
      const Pose3 X_OL = (X_OR ? X_OR->toPose3() : Pose3::identity()) * suite_.lidar.X_RL;
      scans_.push_back({s.t_ns, X_OL, perception::scanInFrame(s, X_OL)});
      if (scans_.size() > kMaxScans) scans_.pop_front();
    }
  // The latest detection frame of each camera.
  std::map<int, const DetectionFrame*> latest;
  for (const DetectionFrame& f : m.detections)
    if (f.camera >= 0 && static_cast<std::size_t>(f.camera) < suite_.cameras.size()) latest[f.camera] = &f;
  std::optional<perception::LeaderHypothesis> nearest;
  double nearest_range = 0.0;
  for (const auto& [camera, frame] : latest) {
    const ScanEntry* best = nullptr;
    for (const ScanEntry& e : scans_) {
      const double dt = std::abs(nsToSeconds(e.t_ns - frame->t_ns));
      if (dt <= p_.max_box_scan_dt_s && (!best || dt < std::abs(nsToSeconds(best->t_ns - frame->t_ns)))) best = &e;
    }
    if (!best) continue;
    const CameraInfo& cam = suite_.cameras[static_cast<std::size_t>(camera)];
    const auto X_OR = poses_.at(frame->t_ns);
    const Pose3 X_OC = (X_OR ? X_OR->toPose3() : Pose3::identity()) * cam.X_RC;
    for (const Detection2D& box : frame->detections) {
      if (!perception::validBox(box) || box.score < p_.min_box_score) continue;
      auto h = perception::hypothesisFromBox(best->cloud_O, best->t_ns, best->X_OL.p, X_OC, cam.intrinsics, box,
                                             p_.selection);
      if (!h) continue;
      // Nearest to the robot's base, whichever camera saw it.
      const Eigen::Vector2d base = X_OR ? Eigen::Vector2d(X_OR->x, X_OR->y) : Eigen::Vector2d::Zero();
      const double r = (h->p_O - base).norm();
      if (!nearest || r < nearest_range) {
        nearest = std::move(h);
        nearest_range = r;
      }
    }
  }
  LeaderEstimate& e = estimate_;
  e.t_ns = m.t_ns;
  if (nearest) {
    if (last_p_ && nearest->t_ns > last_t_ns_) {
      const double dt = nsToSeconds(nearest->t_ns - last_t_ns_);
      const double alpha = 1.0 - std::exp(-dt / p_.velocity_time_constant_s);
      e.v_OL += alpha * ((nearest->p_O - *last_p_) / dt - e.v_OL);
    }
    last_p_ = nearest->p_O;
    last_t_ns_ = nearest->t_ns;
    e.p_OL = nearest->p_O;
  }
  if (!last_p_) return e;  // searching
  e.has_position = true;
  e.state = nsToSeconds(m.t_ns - last_t_ns_) > p_.lost_after_s ? TrackState::kLost : TrackState::kLocked;
  if (e.state == TrackState::kLost) e.v_OL.setZero();
  return e;
}

}  // namespace leash::baselines::tracking
