#include "leash/tracking/lidar_walls.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_set>

#include <Eigen/Eigenvalues>

#include "leash/core/angles.h"
#include "leash/core/error.h"

namespace leash::tracking {

void LidarWallParams::validate() const {
  params::checkFields(*this);
  if (!(min_height_m < max_height_m))
    throw ParamError("max_height_m", "expected a number > min_height_m = " + params::formatNumber(min_height_m) +
                                         ", got " + params::formatNumber(max_height_m));
}

std::vector<aoa::KnownWall> wallsFromScan(const LidarScan& scan, const Pose3& X_RL, const Pose3& X_RA,
                                          const LidarWallParams& p, Rng& rng) {
  // Returns in the ground plane of frame A (its yaw and horizontal position), thinned per grid cell.
  const double yaw_RA = std::atan2(X_RA.R(1, 0), X_RA.R(0, 0));
  const Eigen::Rotation2Dd R_AR(-yaw_RA);
  const Eigen::Vector2d p_RA = X_RA.p.head<2>();
  std::vector<Eigen::Vector2d> pts;
  std::unordered_set<std::uint64_t> cells;
  for (const LidarPoint& pt : scan.points) {
    if (!pt.valid) continue;
    const Eigen::Vector3d p_R = X_RL * Eigen::Vector3d(pt.x, pt.y, pt.z);
    if (!(p_R.z() >= p.min_height_m && p_R.z() <= p.max_height_m)) continue;
    const Eigen::Vector2d q = R_AR * (p_R.head<2>() - p_RA);
    if (!(q.norm() <= p.max_range_m)) continue;
    const auto ix = static_cast<std::int64_t>(std::floor(q.x() / p.cell_m));
    const auto iy = static_cast<std::int64_t>(std::floor(q.y() / p.cell_m));
    const std::uint64_t key = (static_cast<std::uint64_t>(ix) << 32) ^ static_cast<std::uint64_t>(iy & 0xffffffff);
    if (cells.insert(key).second) pts.push_back(q);
  }

  std::vector<aoa::KnownWall> walls;
  std::vector<int> inliers, best_inliers;
  std::vector<std::pair<double, int>> along;
  while (static_cast<int>(walls.size()) < p.max_walls && static_cast<int>(pts.size()) >= p.min_points) {
    best_inliers.clear();
    const auto n = static_cast<std::int64_t>(pts.size());
    for (int it = 0; it < p.iterations; ++it) {
      const auto i = rng.uniformInt(0, n - 1), j = rng.uniformInt(0, n - 1);
      const Eigen::Vector2d d = pts[j] - pts[i];
      if (d.norm() < 2 * p.cell_m) continue;
      const Eigen::Vector2d normal = Eigen::Vector2d(-d.y(), d.x()).normalized();
      inliers.clear();
      for (int k = 0; k < n; ++k)
        if (std::abs(normal.dot(pts[k] - pts[i])) <= p.inlier_m) inliers.push_back(k);
      if (inliers.size() > best_inliers.size()) best_inliers.swap(inliers);
    }
    if (static_cast<int>(best_inliers.size()) < p.min_points) break;
    // Least-squares line through the inliers: centroid and principal axis.
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (int k : best_inliers) c += pts[k];
    c /= static_cast<double>(best_inliers.size());
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (int k : best_inliers) cov += (pts[k] - c) * (pts[k] - c).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
    const Eigen::Vector2d dir = eig.eigenvectors().col(1);
    // The longest run without a gap over max_gap_m.
    along.clear();
    for (int k : best_inliers) along.emplace_back(dir.dot(pts[k] - c), k);
    std::sort(along.begin(), along.end());
    std::size_t run_begin = 0, best_begin = 0, best_end = 0;
    double length = -1.0;
    for (std::size_t k = 1; k <= along.size(); ++k)
      if (k == along.size() || along[k].first - along[k - 1].first > p.max_gap_m) {
        const double run = along[k - 1].first - along[run_begin].first;
        if (run > length) {
          length = run;
          best_begin = run_begin;
          best_end = k;
        }
        run_begin = k;
      }
    if (length >= p.min_length_m && static_cast<int>(best_end - best_begin) >= p.min_points) {
      const Eigen::Vector2d a = c + along[best_begin].first * dir, b = c + along[best_end - 1].first * dir;
      const Eigen::Vector2d normal(-dir.y(), dir.x());
      double dist = normal.dot(c);
      Eigen::Vector2d nrm = normal;
      if (dist < 0) {
        dist = -dist;
        nrm = -normal;
      }
      if (dist > 1e-3) {  // a line through the array centre has no side to be behind
        aoa::KnownWall w;
        w.distance_m = dist;
        w.azimuth_deg = rad2deg(std::atan2(nrm.y(), nrm.x()));
        const Eigen::Vector2d tangent(-nrm.y(), nrm.x());
        w.offset_m = tangent.dot(0.5 * (a + b));
        w.half_length_m = 0.5 * length;
        walls.push_back(w);
      }
    }
    // The best line's inliers leave the set either way, so the search moves on.
    std::vector<bool> drop(pts.size(), false);
    for (int k : best_inliers) drop[static_cast<std::size_t>(k)] = true;
    std::size_t w = 0;
    for (std::size_t k = 0; k < pts.size(); ++k)
      if (!drop[k]) pts[w++] = pts[k];
    pts.resize(w);
  }
  return walls;
}

void dropWallsInFrontOf(std::vector<aoa::KnownWall>& walls, double bearing_A_rad, double range_m) {
  if (!std::isfinite(bearing_A_rad) || !std::isfinite(range_m) || range_m <= 0) return;
  walls.erase(std::remove_if(walls.begin(), walls.end(),
                             [&](const aoa::KnownWall& w) { return w.rayDistance(bearing_A_rad) < range_m; }),
              walls.end());
}

}  // namespace leash::tracking
