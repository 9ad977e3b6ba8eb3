#include "leash/perception/pose_history.h"

#include <cmath>
#include <stdexcept>

#include "leash/core/angles.h"

namespace leash::perception {

PoseHistory::PoseHistory(TimeNs span_ns) : span_ns_(span_ns) {
  if (span_ns <= 0) throw std::invalid_argument("PoseHistory: span must be > 0");
}

bool PoseHistory::add(const Odometry& odometry) {
  const Pose2& X = odometry.X_OR;
  if (!std::isfinite(X.x) || !std::isfinite(X.y) || !std::isfinite(X.yaw)) return false;
  if (!poses_.empty() && odometry.t_ns < poses_.back().t_ns) return false;
  poses_.push_back({odometry.t_ns, X});
  while (poses_.size() > 2 && poses_.back().t_ns - poses_[1].t_ns >= span_ns_) poses_.pop_front();
  return true;
}

std::optional<Pose2> PoseHistory::at(TimeNs t_ns) const {
  if (poses_.empty()) return std::nullopt;
  if (t_ns <= poses_.front().t_ns) return poses_.front().X_OR;
  if (t_ns >= poses_.back().t_ns) return poses_.back().X_OR;
  std::size_t i = 1;
  while (poses_[i].t_ns < t_ns) ++i;
  const Stamped& a = poses_[i - 1];
  const Stamped& b = poses_[i];
  if (b.t_ns == a.t_ns) return b.X_OR;
  const double s = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  Pose2 X;
  X.x = a.X_OR.x + s * (b.X_OR.x - a.X_OR.x);
  X.y = a.X_OR.y + s * (b.X_OR.y - a.X_OR.y);
  X.yaw = wrapToPi(a.X_OR.yaw + s * wrapToPi(b.X_OR.yaw - a.X_OR.yaw));
  return X;
}

std::optional<Pose2> PoseHistory::latest() const {
  if (poses_.empty()) return std::nullopt;
  return poses_.back().X_OR;
}

}  // namespace leash::perception
