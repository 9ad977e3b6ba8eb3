#pragma once
/// @file lidar.h
/// A spinning multi-ring LiDAR, Velodyne VLP-16 by default: 16 rings over +-15 deg (2 deg apart),
/// 0.2 deg azimuth steps at 10 Hz (1800 x 16 = 28,800 firings per scan), Gaussian range noise,
/// minimum and maximum range, mounted on the robot by an extrinsic pose.
///
/// Frames: R is the robot base frame (x forward, y left, z up; `X_WR` its pose in the world),
/// L the sensor frame of leash/core/lidar_description.h, mounted at `X_RL = mount.toPose3()`.
/// The world is frozen during one revolution (no motion distortion): every firing of a scan sees the
/// world and the robot at the scan time.

#include <cstdint>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "leash/core/lidar_description.h"
#include "leash/core/params.h"
#include "leash/core/pose.h"
#include "leash/core/rng.h"
#include "leash/core/time.h"
#include "leash/sim/ray_caster.h"

namespace leash::sim {

/// Default VLP-16 mount: on top of an ANYmal-sized base, 0.6 m above the ground when standing.
inline PoseParams defaultLidarMount() {
  PoseParams p;
  p.z_m = 0.6;
  return p;
}

/// Parameters of the simulated LiDAR (the `lidar:` section of a scene spec).
struct LidarParams {
  LidarDescription model;                 ///< scan pattern and range limits (VLP-16 defaults)
  PoseParams mount = defaultLidarMount();  ///< X_RL, the sensor frame in the robot frame
  double range_noise_std_m = 0.03;         ///< std of the Gaussian range noise [m]

  template <class V>
  void visit(V& v) {
    v.field("model", model, "scan pattern and range limits; the defaults are a Velodyne VLP-16");
    v.field("mount", mount,
            "pose of the sensor frame in the robot frame (x forward, y left, z up); default 0.6 m above the "
            "base origin on the ground");
    v.field("range_noise_std_m", range_noise_std_m,
            "std of the zero-mean Gaussian range noise [m]; 0.03 m is the VLP-16's typical accuracy; 0 = exact",
            params::inRange(0, 10));
  }
  void validate() const { params::checkFields(*this); }
};

/// The LiDAR model. Draws its range noise from the stream Rng(seed, stream_name).
class Lidar {
 public:
  /// Throws ParamError if `params` is invalid. `stream_name` names the noise stream (one per sensor).
  Lidar(const LidarParams& params, std::uint64_t seed, std::string_view stream_name = "sensors/lidar");

  /// One revolution from the robot pose X_WR at time t_ns into `scan` (its memory is reused).
  /// A firing is a valid return if the true range is in [min_range_m, max_range_m]; the reported
  /// range is the true range plus N(0, range_noise_std_m^2) noise (one standard normal per firing,
  /// valid or not, in point order, drawn per scan by a ziggurat), and the point is that range along
  /// the firing direction, in frame L.
  void scan(RayCaster& caster, const Pose3& X_WR, TimeNs t_ns, LidarScan& scan);

  /// The scan pattern.
  const LidarDescription& description() const { return params_.model; }
  /// The parameters.
  const LidarParams& params() const { return params_; }
  /// The mount X_RL.
  const Pose3& X_RL() const { return X_RL_; }
  /// Unit direction of firing (step, ring) in frame L.
  Eigen::Vector3d directionL(int step, int ring) const;

 private:
  LidarParams params_;
  Pose3 X_RL_;
  Rng rng_;
  LidarRays rays_;  ///< unit direction of every firing in L
  std::vector<float> azimuths_rad_;
  std::vector<RayHit> hits_;
  std::vector<double> normals_;  ///< one standard normal per firing, per scan
};

}  // namespace leash::sim
