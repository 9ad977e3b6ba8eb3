#include "leash/perception/planar_people.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include <Eigen/Eigenvalues>

#include "leash/core/error.h"
#include "leash/perception/cloud_ops.h"

namespace leash::perception {

void PlanarPeopleParams::validate() const {
  params::checkFields(*this);
  auto need = [](const char* field, const char* what, double bound, double value) {
    throw ParamError(field, std::string("expected a number ") + what + " = " + params::formatNumber(bound) +
                                ", got " + params::formatNumber(value));
  };
  if (!(min_range_m < max_range_m)) need("max_range_m", "> min_range_m", min_range_m, max_range_m);
  if (min_cluster_points > max_cluster_points)
    need("max_cluster_points", ">= min_cluster_points", min_cluster_points, max_cluster_points);
  if (!(min_leg_width_m <= max_leg_width_m)) need("max_leg_width_m", ">= min_leg_width_m", min_leg_width_m, max_leg_width_m);
  if (!(max_leg_width_m <= max_person_width_m))
    need("max_person_width_m", ">= max_leg_width_m", max_leg_width_m, max_person_width_m);
}

namespace {

struct Cluster {
  std::vector<int> scan_points;  // indices into scan.points
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  double width_m = 0.0;
  double thickness_m = 0.0;
};

/// Largest distance between two of `pts` (exact; clusters are at most max_cluster_points long).
double span(const std::vector<Eigen::Vector2d>& pts) {
  double best = 0.0;
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t j = i + 1; j < pts.size(); ++j) best = std::max(best, (pts[i] - pts[j]).squaredNorm());
  return std::sqrt(best);
}

/// Standard deviation of `pts` across their principal axis: the square root of the smaller eigenvalue
/// of their covariance [m].
double thickness(const std::vector<Eigen::Vector2d>& pts) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& q : pts) mean += q;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
  for (const auto& q : pts) C += (q - mean) * (q - mean).transpose();
  C /= static_cast<double>(pts.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(C, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, eig.eigenvalues()[0]));
}

PlanarPerson personOf(std::vector<int> points, const Eigen::Vector2d& centre, double width_m, double thickness_m,
                      int legs) {
  PlanarPerson p;
  std::sort(points.begin(), points.end());
  p.points = std::move(points);
  p.centre_L = centre;
  p.range_m = centre.norm();
  p.width_m = width_m;
  p.thickness_m = thickness_m;
  p.legs = legs;
  return p;
}

}  // namespace

std::vector<PlanarPerson> extractPlanarPeople(const LidarScan& scan, const PlanarPeopleParams& params) {
  params.validate();
  // The gated returns in the scan plane (z = 0, so that PCL's 3D clustering is the 2D one).
  Cloud plane;
  std::vector<int> scan_index;
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const LidarPoint& pt = scan.points[i];
    if (!pt.valid || !std::isfinite(pt.x) || !std::isfinite(pt.y)) continue;
    const double r = std::hypot(static_cast<double>(pt.x), static_cast<double>(pt.y));
    if (r < params.min_range_m || r > params.max_range_m) continue;
    plane.emplace_back(pt.x, pt.y, 0.0f);
    scan_index.push_back(static_cast<int>(i));
  }
  std::vector<int> all(plane.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  const auto clusters = euclideanClusters(plane, all, params.cluster_tolerance_m, params.min_cluster_points);

  std::vector<Cluster> legs;
  std::vector<PlanarPerson> people;
  std::vector<Eigen::Vector2d> pts;
  for (const std::vector<int>& c : clusters) {
    if (c.size() > static_cast<std::size_t>(params.max_cluster_points)) continue;
    pts.clear();
    Cluster cl;
    for (int k : c) {
      const Eigen::Vector2d q = plane[static_cast<std::size_t>(k)].head<2>().cast<double>();
      pts.push_back(q);
      cl.centroid += q;
      cl.scan_points.push_back(scan_index[static_cast<std::size_t>(k)]);
    }
    cl.centroid /= static_cast<double>(pts.size());
    cl.width_m = span(pts);
    cl.thickness_m = thickness(pts);
    if (cl.width_m < params.min_leg_width_m || cl.width_m > params.max_person_width_m) continue;
    if (cl.width_m <= params.max_leg_width_m)
      legs.push_back(std::move(cl));
    else if (cl.thickness_m >= params.min_person_thickness_m)
      people.push_back(personOf(std::move(cl.scan_points), cl.centroid, cl.width_m, cl.thickness_m, 0));
  }

  std::vector<char> paired(legs.size(), 0);
  if (params.pair_legs) {
    // Closest pairs first; ties by index, so the result does not depend on the sort's stability.
    std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
    for (std::size_t i = 0; i < legs.size(); ++i)
      for (std::size_t j = i + 1; j < legs.size(); ++j) {
        const double d = (legs[i].centroid - legs[j].centroid).norm();
        if (d <= params.max_leg_pair_distance_m) pairs.emplace_back(d, i, j);
      }
    std::sort(pairs.begin(), pairs.end());
    for (const auto& [d, i, j] : pairs) {
      if (paired[i] || paired[j]) continue;
      paired[i] = paired[j] = 1;
      std::vector<int> points = legs[i].scan_points;
      points.insert(points.end(), legs[j].scan_points.begin(), legs[j].scan_points.end());
      std::vector<Eigen::Vector2d> both;
      for (int k : points)
        both.emplace_back(scan.points[static_cast<std::size_t>(k)].x, scan.points[static_cast<std::size_t>(k)].y);
      people.push_back(
          personOf(std::move(points), 0.5 * (legs[i].centroid + legs[j].centroid), span(both), thickness(both), 2));
    }
  }
  for (std::size_t i = 0; i < legs.size(); ++i)
    if (!paired[i] && (!params.pair_legs || params.single_legs_are_people))
      people.push_back(personOf(std::move(legs[i].scan_points), legs[i].centroid, legs[i].width_m, legs[i].thickness_m, 1));

  std::sort(people.begin(), people.end(), [](const PlanarPerson& a, const PlanarPerson& b) {
    return a.range_m < b.range_m || (a.range_m == b.range_m && a.points < b.points);
  });
  return people;
}

}  // namespace leash::perception
