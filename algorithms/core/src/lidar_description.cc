#include "leash/core/lidar_description.h"

#include <cmath>
#include <string>

#include "leash/core/angles.h"
#include "leash/core/error.h"

namespace leash {

using params::formatNumber;

void LidarDescription::validate() const {
  params::checkFields(*this);
  if (num_rings > 1 ? !(min_elevation_deg < max_elevation_deg) : !(min_elevation_deg <= max_elevation_deg))
    throw ParamError("min_elevation_deg", std::string("expected a number ") + (num_rings > 1 ? "<" : "<=") +
                                              " max_elevation_deg (" + formatNumber(max_elevation_deg) + "), got " +
                                              formatNumber(min_elevation_deg));
  if (!(min_range_m < max_range_m))
    throw ParamError("min_range_m", "expected a number < max_range_m (" + formatNumber(max_range_m) + "), got " +
                                        formatNumber(min_range_m));
  const double steps = 360.0 / azimuth_step_deg;
  if (std::abs(steps - std::round(steps)) > 1e-6 * steps)
    throw ParamError("azimuth_step_deg",
                     "expected a step that divides 360 deg into an integer number of firings, got " +
                         formatNumber(azimuth_step_deg));
}

int LidarDescription::azimuthSteps() const { return static_cast<int>(std::lround(360.0 / azimuth_step_deg)); }

double LidarDescription::ringElevationRad(int ring) const {
  if (num_rings == 1) return deg2rad(min_elevation_deg);
  return deg2rad(min_elevation_deg + ring * (max_elevation_deg - min_elevation_deg) / (num_rings - 1));
}

double LidarDescription::azimuthRad(int step) const { return kTwoPi * step / azimuthSteps(); }

}  // namespace leash
