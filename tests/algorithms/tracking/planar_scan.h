#pragma once
// Synthetic planar laser scans for the tests: legs (circles) and walls (segments) ray-cast from the
// origin of L at the real ROS1 bag's resolution (512 beams from -90 to +90 deg, 5.6 m maximum range).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "leash/core/angles.h"
#include "leash/core/lidar_description.h"

namespace leash::test {

struct Circle {
  Eigen::Vector2d c;
  double r = 0.06;  // a leg
};
struct Segment {
  Eigen::Vector2d a, b;
};

/// A planar scan of `circles` and `segments` from L's origin: 512 beams from -90 to +90 deg, returns
/// beyond 5.6 m invalid (the bag's scanner).
inline LidarScan planarScan(const std::vector<Circle>& circles, const std::vector<Segment>& segments) {
  LidarScan s;
  s.num_rings = 1;
  s.azimuth_steps = 512;
  const double step = kPi / 512.0;
  for (int i = 0; i < 512; ++i) {
    const double a = -kPi / 2 + i * step;
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    double best = std::numeric_limits<double>::infinity();
    for (const Circle& c : circles) {
      const double b = d.dot(c.c), disc = b * b - (c.c.squaredNorm() - c.r * c.r);
      if (disc >= 0 && b - std::sqrt(disc) > 0) best = std::min(best, b - std::sqrt(disc));
    }
    for (const Segment& g : segments) {
      const Eigen::Vector2d e = g.b - g.a;
      const double den = d.x() * e.y() - d.y() * e.x();
      if (std::abs(den) < 1e-12) continue;
      const double t = (g.a.x() * e.y() - g.a.y() * e.x()) / den;
      const double u = (g.a.x() * d.y() - g.a.y() * d.x()) / den;
      if (t > 0 && u >= 0 && u <= 1) best = std::min(best, t);
    }
    LidarPoint p;
    p.azimuth_rad = static_cast<float>(a);
    p.valid = best <= 5.6;
    if (p.valid) {
      p.range_m = static_cast<float>(best);
      p.x = static_cast<float>(best * d.x());
      p.y = static_cast<float>(best * d.y());
    }
    s.points.push_back(p);
  }
  return s;
}

/// Two legs of a person standing at `centre`, `apart` metres apart across the line of sight from L.
inline std::vector<Circle> legsAt(const Eigen::Vector2d& centre, double apart = 0.3) {
  const Eigen::Vector2d across = Eigen::Vector2d(-centre.y(), centre.x()).normalized() * (apart / 2);
  return {Circle{centre + across}, Circle{centre - across}};
}

}  // namespace leash::test
