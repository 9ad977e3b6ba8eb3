#pragma once
// A small analytic world for the tracker's tests and benchmark: people as vertical cylinders on a floor,
// optionally a wall, seen by a VLP-16-like LiDAR (exact ray-cylinder / ray-plane hits), a front camera
// whose person boxes are the projected cylinders, and a stand-in AoA estimator that returns a set bearing.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "leash/aoa/estimator.h"
#include "leash/core/messages.h"

namespace leash::test {

struct Cylinder {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();  // centre in R (the robot stands at O's origin) [m]
  double radius_m = 0.25;
  double height_m = 1.75;
};

struct SyntheticWorld {
  std::vector<Cylinder> people;
  std::optional<double> wall_x_m;  // a wall x = wall_x_m facing the robot
  double lidar_height_m = 0.6;
  double azimuth_step_deg = 0.2;   // 0.2 deg: 1800 columns x 16 rings = 28,800 firings (VLP-16 at 10 Hz)
};

// Robot at O's origin, yaw 0: R = O. LiDAR at (0, 0, lidar_height_m), one front camera at the same place,
// an AoA array at (0, 0, 0.7).
inline SensorSuite syntheticSuite(const SyntheticWorld& w, bool with_aoa = true) {
  SensorSuite s;
  s.odometry_rate_hz = 50;
  s.has_lidar = true;
  s.lidar.X_RL = Pose3::fromXyzRpy(0, 0, w.lidar_height_m, 0, 0, 0);
  s.lidar.model.azimuth_step_deg = w.azimuth_step_deg;
  CameraInfo cam;
  cam.name = "front";
  cam.has_detector = true;
  cam.intrinsics = CameraIntrinsics{};
  cam.X_RC.p = Eigen::Vector3d(0, 0, w.lidar_height_m);
  cam.X_RC.R << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // optical z forward = x_R, x right = -y_R, y down = -z_R
  cam.max_range_m = 20;
  s.cameras.push_back(cam);
  s.has_aoa = with_aoa;
  s.aoa.X_RA = Pose3::fromXyzRpy(0, 0, 0.7, 0, 0, 0);
  return s;
}

// One revolution at time t_ns, in frame L (= R shifted up).
inline LidarScan syntheticScan(const SyntheticWorld& w, TimeNs t_ns) {
  LidarDescription d;
  d.azimuth_step_deg = w.azimuth_step_deg;
  LidarScan scan;
  scan.t_ns = t_ns;
  scan.num_rings = d.num_rings;
  scan.azimuth_steps = d.azimuthSteps();
  scan.points.resize(static_cast<std::size_t>(scan.num_rings * scan.azimuth_steps));
  const Eigen::Vector3d o(0, 0, w.lidar_height_m);
  for (int a = 0; a < scan.azimuth_steps; ++a) {
    const double az = d.azimuthRad(a);
    for (int r = 0; r < scan.num_rings; ++r) {
      const double el = d.ringElevationRad(r);
      const Eigen::Vector3d dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      double best = std::numeric_limits<double>::infinity();
      if (dir.z() < -1e-9) best = -o.z() / dir.z();  // the floor
      if (w.wall_x_m && dir.x() > 1e-9) best = std::min(best, (*w.wall_x_m - o.x()) / dir.x());
      const Eigen::Vector2d dxy = dir.head<2>();
      for (const Cylinder& c : w.people) {
        const Eigen::Vector2d f = o.head<2>() - c.p;
        const double A = dxy.squaredNorm(), B = 2 * f.dot(dxy), C = f.squaredNorm() - c.radius_m * c.radius_m;
        const double disc = B * B - 4 * A * C;
        if (A < 1e-12 || disc < 0) continue;
        const double s = (-B - std::sqrt(disc)) / (2 * A);
        if (s <= 0) continue;
        const double z = o.z() + s * dir.z();
        if (z >= 0 && z <= c.height_m) best = std::min(best, s);
      }
      LidarPoint& p = scan.points[static_cast<std::size_t>(a * scan.num_rings + r)];
      p.azimuth_rad = static_cast<float>(az);
      p.ring = static_cast<std::uint16_t>(r);
      if (best < d.min_range_m || best > 30.0) continue;
      const Eigen::Vector3d q = best * dir;
      p.x = static_cast<float>(q.x());
      p.y = static_cast<float>(q.y());
      p.z = static_cast<float>(q.z());
      p.range_m = static_cast<float>(best);
      p.valid = true;
    }
  }
  return scan;
}

// The person boxes of the front camera (the projected cylinders' silhouettes, clipped to the image).
inline DetectionFrame syntheticDetections(const SyntheticWorld& w, const SensorSuite& s, TimeNs t_ns) {
  DetectionFrame f;
  f.t_ns = t_ns;
  f.camera = 0;
  const CameraInfo& cam = s.cameras[0];
  const Pose3 X_CR = cam.X_RC.inverse();
  const CameraIntrinsics& k = cam.intrinsics;
  for (const Cylinder& c : w.people) {
    double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
    bool front = true;
    // The silhouette's edges: the points of the circle perpendicular to the line of sight.
    const Eigen::Vector2d los = (c.p - cam.X_RC.p.head<2>()).normalized();
    const Eigen::Vector2d side(-los.y(), los.x());
    for (double sgn : {-1.0, 1.0})
      for (double z : {0.0, c.height_m}) {
        const Eigen::Vector2d e = c.p + sgn * c.radius_m * side;
        const Eigen::Vector3d q = X_CR * Eigen::Vector3d(e.x(), e.y(), z);
        if (q.z() <= 0.1) front = false;
        const double u = k.fx * q.x() / q.z() + k.cx, v = k.fy * q.y() / q.z() + k.cy;
        u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
      }
    u0 = std::max(u0, 0.0), v0 = std::max(v0, 0.0);
    u1 = std::min(u1, k.width - 1.0), v1 = std::min(v1, k.height - 1.0);
    if (!front || u0 >= u1 || v0 >= v1) continue;
    Detection2D b;
    b.u_min = static_cast<float>(u0), b.u_max = static_cast<float>(u1);
    b.v_min = static_cast<float>(v0), b.v_max = static_cast<float>(v1);
    b.score = 0.9f;
    f.detections.push_back(b);
  }
  return f;
}

// An estimator that returns `*bearing` (frame A) for every cycle; nullopt: invalid.
class FixedBearingEstimator final : public aoa::Estimator {
 public:
  explicit FixedBearingEstimator(std::shared_ptr<std::optional<double>> bearing) : bearing_(std::move(bearing)) {}
  aoa::Estimate estimate(const AoaCycle&) override {
    aoa::Estimate e;
    e.valid = bearing_->has_value();
    e.bearing_rad = e.valid ? **bearing_ : 0.0;
    return e;
  }
  const std::vector<double>& lastSpectrumDb() const override { return none_; }
  std::vector<double> spectrumGridRad() const override { return {}; }
  std::string name() const override { return "fixed"; }
  int snapshotsPerSlot() const override { return 1; }

 private:
  std::shared_ptr<std::optional<double>> bearing_;
  std::vector<double> none_;
};

// An estimator that returns the set candidates (bearing in frame A [rad], relative power), strongest
// first, for every cycle; an empty list: invalid. With `uses_walls` it asks for a map of reflectors and
// keeps the last walls and range hint it was given.
class CandidateListEstimator final : public aoa::Estimator {
 public:
  using List = std::vector<std::pair<double, double>>;
  explicit CandidateListEstimator(std::shared_ptr<List> candidates) : candidates_(std::move(candidates)) {}
  aoa::Estimate estimate(const AoaCycle&) override {
    aoa::Estimate e;
    e.valid = !candidates_->empty();
    for (const auto& [bearing, power] : *candidates_) {
      if (e.num_candidates == aoa::kMaxBearingCandidates) break;
      aoa::BearingCandidate& c = e.candidates[static_cast<std::size_t>(e.num_candidates++)];
      c.bearing_rad = bearing;
      c.relative_power = power;
      c.quality = power;
    }
    if (e.valid) e.bearing_rad = e.candidates[0].bearing_rad;
    return e;
  }
  const std::vector<double>& lastSpectrumDb() const override { return none_; }
  std::vector<double> spectrumGridRad() const override { return {}; }
  std::string name() const override { return "candidate_list"; }
  int snapshotsPerSlot() const override { return 1; }
  void setKnownWalls(const std::vector<aoa::KnownWall>& walls) override {
    walls_ = walls;
    ++wall_calls_;
  }
  void setRangeHint(double min_m, double max_m) override {
    hint_min_m_ = min_m;
    hint_max_m_ = max_m;
  }
  bool usesKnownWalls() const override { return uses_walls; }

  bool uses_walls = false;
  std::vector<aoa::KnownWall> walls_;
  int wall_calls_ = 0;
  double hint_min_m_ = 0.0, hint_max_m_ = 0.0;

 private:
  std::shared_ptr<List> candidates_;
  std::vector<double> none_;
};

// One 100 ms tracker inbox at time t: odometry at the origin, a scan, the detections (if any) and an
// AoA cycle (if with_aoa).
inline SensorFrame syntheticFrame(const SyntheticWorld& w, const SensorSuite& s, TimeNs t_ns, bool detections = true,
                                  bool with_aoa = true) {
  SensorFrame f;
  f.t_ns = t_ns;
  Odometry o;
  o.t_ns = t_ns;
  f.odometry.push_back(o);
  f.lidar.push_back(syntheticScan(w, t_ns));
  if (detections) f.detections.push_back(syntheticDetections(w, s, t_ns));
  if (with_aoa) {
    AoaCycle c;
    c.t_ns = t_ns;
    f.aoa.push_back(c);
  }
  return f;
}

}  // namespace leash::test
