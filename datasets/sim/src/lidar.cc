#include "leash/sim/lidar.h"

#include "gaussian_fill.h"

#include <cmath>

namespace leash::sim {

Lidar::Lidar(const LidarParams& params, std::uint64_t seed, std::string_view stream_name)
    : params_((params.validate(), params)), X_RL_(params.mount.toPose3()), rng_(seed, stream_name), rays_(params_.model) {
  const int steps = rays_.steps();
  azimuths_rad_.resize(static_cast<std::size_t>(steps));
  for (int a = 0; a < steps; ++a) azimuths_rad_[static_cast<std::size_t>(a)] = static_cast<float>(params_.model.azimuthRad(a));
  const std::size_t n = static_cast<std::size_t>(steps) * static_cast<std::size_t>(rays_.rings());
  hits_.resize(n);
  normals_.resize(n);
}

Eigen::Vector3d Lidar::directionL(int step, int ring) const {
  return {rays_.x(step, ring), rays_.y(step, ring), rays_.z(ring)};
}

void Lidar::scan(RayCaster& caster, const Pose3& X_WR, TimeNs t_ns, LidarScan& scan) {
  const LidarDescription& m = params_.model;
  const Pose3 X_WL = X_WR * X_RL_;
  const std::size_t n = hits_.size();
  caster.castRings(X_WL, rays_, m.max_range_m, hits_.data());

  scan.t_ns = t_ns;
  scan.num_rings = m.num_rings;
  scan.azimuth_steps = rays_.steps();
  scan.points.resize(n);
  const double sigma = params_.range_noise_std_m;
  // One standard normal per firing for the whole scan (ziggurat).
  if (sigma > 0.0) internal::fillStandardNormalZiggurat(rng_, normals_.data(), n);
  const double min_range = m.min_range_m, max_range = m.max_range_m;
  const int rings = m.num_rings;
  const double* cos_az = rays_.cosAzimuth();
  const double* sin_az = rays_.sinAzimuth();
  std::size_t i = 0;
  for (int a = 0; a < scan.azimuth_steps; ++a) {
    const float azimuth = azimuths_rad_[static_cast<std::size_t>(a)];
    for (int r = 0; r < rings; ++r, ++i) {
      const RayHit& h = hits_[i];
      LidarPoint pt;
      pt.ring = static_cast<std::uint16_t>(r);
      pt.azimuth_rad = azimuth;
      pt.valid = h.range_m >= min_range && h.range_m <= max_range;  // a miss has infinite range
      if (pt.valid) {
        pt.hit_id = h.id;
        const double range = sigma > 0.0 ? h.range_m + sigma * normals_[i] : h.range_m;
        // The firing's direction as LidarRays defines it.
        const double ce = rays_.cosElevation(r);
        pt.range_m = static_cast<float>(range);
        pt.x = static_cast<float>(range * (ce * cos_az[a]));
        pt.y = static_cast<float>(range * (ce * sin_az[a]));
        pt.z = static_cast<float>(range * rays_.sinElevation(r));
      }
      scan.points[i] = pt;
    }
  }
}

}  // namespace leash::sim
