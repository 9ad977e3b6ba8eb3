#include "leash/navigation/footprint_contact.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace leash::navigation {
namespace {

Eigen::Vector2d clampToBox(const Eigen::Vector2d& p, const Eigen::Vector2d& centre, const Eigen::Vector2d& half) {
  return {std::clamp(p.x(), centre.x() - half.x(), centre.x() + half.x()),
          std::clamp(p.y(), centre.y() - half.y(), centre.y() + half.y())};
}

/// A point of the intersection of the convex polygon `poly` (n vertices, counter-clockwise or not)
/// with the axis-aligned box (centre, half): the mean of the vertices of the clipped polygon
/// (Sutherland-Hodgman against the box's four sides). The polygons must intersect.
Eigen::Vector2d pointInIntersection(std::array<Eigen::Vector2d, 8> poly, int n, const Eigen::Vector2d& centre,
                                    const Eigen::Vector2d& half) {
  for (int side = 0; side < 4; ++side) {
    const int axis = side / 2;
    const double sign = side % 2 == 0 ? 1.0 : -1.0;  // keep sign * (p[axis] - limit) <= 0
    const double limit = centre(axis) + sign * half(axis);
    std::array<Eigen::Vector2d, 8> out;
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d& a = poly[static_cast<std::size_t>(i)];
      const Eigen::Vector2d& b = poly[static_cast<std::size_t>((i + 1) % n)];
      const double da = sign * (a(axis) - limit), db = sign * (b(axis) - limit);
      if (da <= 0.0 && m < 8) out[static_cast<std::size_t>(m++)] = a;
      if (((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0)) && m < 8)
        out[static_cast<std::size_t>(m++)] = a + (da / (da - db)) * (b - a);
    }
    poly = out;
    n = m;
    if (n == 0) return clampToBox(centre, centre, half);
  }
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) mean += poly[static_cast<std::size_t>(i)];
  return mean / n;
}

}  // namespace

FootprintContact footprintContact(const FootprintInfo& fp, const Pose2& X_OR, const Eigen::Vector3d& c,
                                  const Eigen::Vector3d& half) {
  FootprintContact out;
  // Vertical: the footprint spans [0, height], the box [c.z - half.z, c.z + half.z].
  const double box_lo = c.z() - half.z(), box_hi = c.z() + half.z(), top = fp.height_m;
  double dz = 0.0, z_robot = 0.0, z_box = 0.0;
  if (box_lo > top) {
    dz = box_lo - top;
    z_robot = top;
    z_box = box_lo;
  } else if (box_hi < 0.0) {
    dz = -box_hi;
    z_robot = 0.0;
    z_box = box_hi;
  } else {
    z_robot = z_box = 0.5 * (std::max(0.0, box_lo) + std::min(top, box_hi));
  }

  // Planar: the yawed rectangle (half extents a, b) against the axis-aligned one (hx, hy).
  const double a = 0.5 * fp.length_m, b = 0.5 * fp.width_m;
  const double cs = std::cos(X_OR.yaw), sn = std::sin(X_OR.yaw);
  const Eigen::Vector2d p(X_OR.x, X_OR.y), cb(c.x(), c.y()), hb(half.x(), half.y());
  const Eigen::Vector2d d_O = cb - p;
  const Eigen::Vector2d d_R(cs * d_O.x() + sn * d_O.y(), -sn * d_O.x() + cs * d_O.y());
  const double acs = std::abs(cs), asn = std::abs(sn);
  const bool separated = std::abs(d_O.x()) > a * acs + b * asn + hb.x() ||  // separating axes: x_O, y_O,
                         std::abs(d_O.y()) > a * asn + b * acs + hb.y() ||  // x_R, y_R
                         std::abs(d_R.x()) > a + hb.x() * acs + hb.y() * asn ||
                         std::abs(d_R.y()) > b + hb.x() * asn + hb.y() * acs;
  Eigen::Vector2d robot_xy, box_xy;
  double dxy2 = 0.0;
  if (!separated) {
    if (dz == 0.0) {
      out.overlap = true;
      out.p_O_robot = {p.x(), p.y(), z_robot};
      out.p_O_box = {cb.x(), cb.y(), z_box};
      return out;
    }
    // The box is above or below: a vertical pair over a point both cover.
    std::array<Eigen::Vector2d, 8> corners;
    for (int k = 0; k < 4; ++k) {
      const double x = (k == 0 || k == 3) ? -a : a, y = k < 2 ? -b : b;  // counter-clockwise
      corners[static_cast<std::size_t>(k)] = p + Eigen::Vector2d(cs * x - sn * y, sn * x + cs * y);
    }
    robot_xy = box_xy = pointInIntersection(corners, 4, cb, hb);
  } else {
    // Disjoint convex polygons: the nearest pair has a vertex of one of them.
    dxy2 = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d corner_O = cb + Eigen::Vector2d((k & 1) ? hb.x() : -hb.x(), (k & 2) ? hb.y() : -hb.y());
      const Eigen::Vector2d rel = corner_O - p;
      const Eigen::Vector2d local(cs * rel.x() + sn * rel.y(), -sn * rel.x() + cs * rel.y());
      const Eigen::Vector2d on_robot(std::clamp(local.x(), -a, a), std::clamp(local.y(), -b, b));
      const double e2 = (local - on_robot).squaredNorm();
      if (e2 < dxy2) {
        dxy2 = e2;
        robot_xy = p + Eigen::Vector2d(cs * on_robot.x() - sn * on_robot.y(), sn * on_robot.x() + cs * on_robot.y());
        box_xy = corner_O;
      }
    }
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d local((k & 1) ? a : -a, (k & 2) ? b : -b);
      const Eigen::Vector2d corner_O = p + Eigen::Vector2d(cs * local.x() - sn * local.y(), sn * local.x() + cs * local.y());
      const Eigen::Vector2d on_box = clampToBox(corner_O, cb, hb);
      const double e2 = (corner_O - on_box).squaredNorm();
      if (e2 < dxy2) {
        dxy2 = e2;
        robot_xy = corner_O;
        box_xy = on_box;
      }
    }
  }
  out.distance_m = std::sqrt(dxy2 + dz * dz);
  out.p_O_robot = {robot_xy.x(), robot_xy.y(), z_robot};
  out.p_O_box = {box_xy.x(), box_xy.y(), z_box};
  return out;
}

}  // namespace leash::navigation
