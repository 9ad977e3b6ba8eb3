#pragma once
/// @file lidar_description.h
/// A spinning multi-ring LiDAR (Velodyne VLP-16 by default) as the simulator produces it and the
/// tracking code consumes it, and the scan it delivers.
///
/// Frame L (the sensor frame): origin at the optical centre, z up along the spin axis, x forward
/// (azimuth 0). Ring r (0 = lowest) is at elevation el_r = min_elevation + r * (max - min) /
/// (num_rings - 1) above the x-y plane; azimuth step a points at az_a = a * azimuth_step,
/// counter-clockwise from +x_L. A return at range rho lies at rho (cos el cos az, cos el sin az, sin el).

#include <cstdint>
#include <vector>

#include "leash/core/params.h"
#include "leash/core/time.h"

namespace leash {

/// The scan pattern and range limits of a spinning LiDAR.
struct LidarDescription {
  int num_rings = 16;               ///< lasers stacked in elevation
  double min_elevation_deg = -15.0;  ///< elevation of ring 0 [deg]
  double max_elevation_deg = 15.0;   ///< elevation of the top ring [deg]
  double azimuth_step_deg = 0.2;     ///< azimuth between consecutive firings [deg]
  double rate_hz = 10.0;             ///< revolutions (scans) per second [Hz]
  double min_range_m = 0.4;          ///< returns closer than this are dropped [m]
  double max_range_m = 100.0;        ///< returns farther than this are dropped [m]

  template <class V>
  void visit(V& v) {
    v.field("num_rings", num_rings, "lasers stacked in elevation; 16 for the VLP-16", params::inRange(1, 256));
    v.field("min_elevation_deg", min_elevation_deg, "elevation of the lowest ring [deg]; -15 for the VLP-16",
            params::inRange(-90, 90));
    v.field("max_elevation_deg", max_elevation_deg,
            "elevation of the highest ring [deg]; +15 for the VLP-16 (2 deg between rings)", params::inRange(-90, 90));
    v.field("azimuth_step_deg", azimuth_step_deg,
            "azimuth between firings [deg]; must divide 360; 0.2 deg at 10 Hz for the VLP-16 (1800 per turn)",
            params::inHalfOpenRange(0, 360));
    v.field("rate_hz", rate_hz, "revolutions per second [Hz]; 10 Hz (the VLP-16 runs at 5-20 Hz)",
            params::inRange(0.1, 100));
    v.field("min_range_m", min_range_m,
            "returns closer than this are dropped [m]; 0.4 m keeps the robot's own body out of the scan",
            params::atLeast(0));
    v.field("max_range_m", max_range_m, "returns farther than this are dropped [m]; 100 m for the VLP-16",
            params::greaterThan(0));
  }
  /// Field bounds, then: min_elevation_deg <= max_elevation_deg (equal only for one ring),
  /// min_range_m < max_range_m, and 360 / azimuth_step_deg an integer (within 1e-6).
  void validate() const;

  /// Firings per revolution: round(360 / azimuth_step_deg).
  int azimuthSteps() const;
  /// Elevation of ring r [rad].
  double ringElevationRad(int ring) const;
  /// Azimuth of firing a [rad], counter-clockwise from +x_L.
  double azimuthRad(int step) const;
};

/// One return (or missing return) of a scan. Coordinates are in the sensor frame L [m].
struct LidarPoint {
  float x = 0.0f;              ///< [m], 0 if !valid
  float y = 0.0f;              ///< [m], 0 if !valid
  float z = 0.0f;              ///< [m], 0 if !valid
  float range_m = 0.0f;        ///< measured range [m]; 0 if !valid
  float azimuth_rad = 0.0f;    ///< firing azimuth, counter-clockwise from +x_L [rad]
  std::uint16_t ring = 0;      ///< ring index, 0 = lowest elevation
  bool valid = false;          ///< false: no return within [min_range_m, max_range_m]
  std::int32_t hit_id = -1;    ///< ground-truth id of the surface hit (simulation only), -1 = none
};

/// One full revolution, ordered azimuth-major: `points[a * num_rings + r]` is firing a of ring r.
/// All firings are present; missing returns have `valid == false`.
struct LidarScan {
  TimeNs t_ns = 0;                 ///< time of the scan (start of the revolution)
  int num_rings = 0;               ///< rings per firing column
  int azimuth_steps = 0;           ///< firing columns per revolution
  std::vector<LidarPoint> points;  ///< num_rings * azimuth_steps entries
};

}  // namespace leash
