#include "leash/perception/cloud_ops.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/console/print.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

namespace leash::perception {
namespace {

bool finite(const Eigen::Vector3f& p) { return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()); }

pcl::PointCloud<pcl::PointXYZ>::Ptr toPcl(const Cloud& cloud, const std::vector<int>& indices) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr out(new pcl::PointCloud<pcl::PointXYZ>);
  out->points.reserve(indices.size());
  for (int i : indices) {
    const Eigen::Vector3f& p = cloud[static_cast<std::size_t>(i)];
    out->points.emplace_back(p.x(), p.y(), p.z());
  }
  out->width = static_cast<std::uint32_t>(out->points.size());
  out->height = 1;
  out->is_dense = true;
  return out;
}

double xyDiagonal(const Cloud& cloud, const std::vector<int>& indices) {
  float x0 = std::numeric_limits<float>::max(), y0 = x0, x1 = -x0, y1 = -x0;
  for (int i : indices) {
    const Eigen::Vector3f& p = cloud[static_cast<std::size_t>(i)];
    x0 = std::min(x0, p.x());
    x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y());
    y1 = std::max(y1, p.y());
  }
  if (indices.empty()) return 0.0;
  return std::hypot(static_cast<double>(x1 - x0), static_cast<double>(y1 - y0));
}

// The span of a plane's inliers: for a steep plane the longest run along its horizontal direction
// without a gap wider than max_gap; for a flat one the x-y diagonal.
double planeSpan(const Cloud& cloud, const std::vector<int>& indices, const Eigen::Vector3f& normal, double max_gap) {
  if (std::abs(normal.z()) >= 0.866f) return xyDiagonal(cloud, indices);
  const Eigen::Vector2f h = Eigen::Vector2f(-normal.y(), normal.x()).normalized();
  std::vector<float> s;
  s.reserve(indices.size());
  for (int i : indices) s.push_back(h.dot(cloud[static_cast<std::size_t>(i)].head<2>()));
  std::sort(s.begin(), s.end());
  double best = 0.0;
  std::size_t start = 0;
  for (std::size_t k = 1; k <= s.size(); ++k)
    if (k == s.size() || s[k] - s[k - 1] > max_gap) {
      best = std::max(best, static_cast<double>(s[k - 1] - s[start]));
      start = k;
    }
  return best;
}

}  // namespace

PlaneRemoval removeLargePlanes(const Cloud& cloud, const PlaneParams& params) {
  params.validate();
  // RANSAC finding no plane is an outcome here, not an error for PCL's console.
  static const bool quiet = [] {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    return true;
  }();
  (void)quiet;
  PlaneRemoval out;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (finite(cloud[i])) out.kept.push_back(static_cast<int>(i));
  // Floors first (planes perpendicular to z), then walls (planes parallel to z): a free plane could
  // take a body's front together with the floor's line under it.
  pcl::SACSegmentation<pcl::PointXYZ> seg;  // not random: PCL seeds its generator with a fixed value
  seg.setOptimizeCoefficients(false);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setMaxIterations(params.max_iterations);
  seg.setDistanceThreshold(params.distance_threshold_m);
  seg.setAxis(Eigen::Vector3f::UnitZ());
  seg.setEpsAngle(params.max_tilt_deg * M_PI / 180.0);
  // Each fit runs on `pool`: the kept points minus the inliers of planes that were fitted but not large
  // (set aside, so that a smaller wall behind a dense body front can still be found; they stay kept).
  std::vector<int> pool = out.kept;
  enum class Fit { kRemoved, kSetAside, kNone };
  const auto tryPlane = [&](pcl::SacModel model) -> Fit {
    if (pool.size() < static_cast<std::size_t>(params.min_inliers)) return Fit::kNone;
    const auto pc = toPcl(cloud, pool);
    pcl::PointIndices inliers;
    pcl::ModelCoefficients coeffs;
    seg.setModelType(model);
    seg.setInputCloud(pc);
    seg.segment(inliers, coeffs);
    if (inliers.indices.size() < static_cast<std::size_t>(params.min_inliers) || coeffs.values.size() != 4) return Fit::kNone;
    Eigen::Vector4f plane(coeffs.values[0], coeffs.values[1], coeffs.values[2], coeffs.values[3]);
    const float norm = plane.head<3>().norm();
    if (!(norm > 0.0f)) return Fit::kNone;
    plane /= norm;
    std::vector<int> on_plane;
    on_plane.reserve(inliers.indices.size());
    for (int k : inliers.indices) on_plane.push_back(pool[static_cast<std::size_t>(k)]);
    bool large = planeSpan(cloud, on_plane, plane.head<3>(), params.max_gap_m) >= params.min_extent_m;
    if (large && model == pcl::SACMODEL_PERPENDICULAR_PLANE) {
      // A floor has (almost) nothing below it; a level slice through bodies and walls does.
      if (plane.z() < 0.0f) plane = -plane;
      std::size_t below = 0;
      const float thr = static_cast<float>(params.distance_threshold_m);
      for (int i : out.kept)
        if (plane.head<3>().dot(cloud[static_cast<std::size_t>(i)]) + plane[3] < -thr) ++below;
      large = static_cast<double>(below) <= params.max_below_fraction * static_cast<double>(out.kept.size());
    }
    std::vector<char> drop(cloud.size(), 0);
    for (int i : on_plane) drop[static_cast<std::size_t>(i)] = 1;
    const auto without = [&](std::vector<int>& v) {
      v.erase(std::remove_if(v.begin(), v.end(), [&](int i) { return drop[static_cast<std::size_t>(i)] != 0; }), v.end());
    };
    without(pool);
    if (!large) return Fit::kSetAside;
    without(out.kept);
    out.planes.push_back(plane);
    return Fit::kRemoved;
  };
  for (pcl::SacModel model : {pcl::SACMODEL_PERPENDICULAR_PLANE, pcl::SACMODEL_PARALLEL_PLANE})
    for (int attempt = 0; attempt < params.max_planes + params.max_set_aside &&
                          static_cast<int>(out.planes.size()) < params.max_planes;
         ++attempt) {
      const Fit f = tryPlane(model);
      if (f == Fit::kNone || (f == Fit::kSetAside && attempt >= params.max_set_aside + static_cast<int>(out.planes.size())))
        break;
    }
  // A plane's points that were set aside with an earlier plane before it was found go with it too.
  if (!out.planes.empty()) {
    std::vector<int> rest;
    rest.reserve(out.kept.size());
    const float thr = static_cast<float>(params.distance_threshold_m);
    for (int i : out.kept) {
      const Eigen::Vector3f& p = cloud[static_cast<std::size_t>(i)];
      bool on = false;
      for (const Eigen::Vector4f& pl : out.planes) on = on || std::abs(pl.head<3>().dot(p) + pl[3]) <= thr;
      if (!on) rest.push_back(i);
    }
    out.kept.swap(rest);
  }
  return out;
}

std::vector<int> outsidePlanes(const Cloud& cloud, const std::vector<Eigen::Vector4f>& planes, double threshold_m) {
  std::vector<int> out;
  out.reserve(cloud.size());
  const float t = static_cast<float>(threshold_m);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud[i];
    if (!finite(p)) continue;
    bool on = false;
    for (const Eigen::Vector4f& pl : planes)
      if (std::abs(pl.head<3>().dot(p) + pl[3]) <= t) {
        on = true;
        break;
      }
    if (!on) out.push_back(static_cast<int>(i));
  }
  return out;
}

std::vector<std::vector<int>> euclideanClusters(const Cloud& cloud, const std::vector<int>& indices, double tolerance_m,
                                                int min_points) {
  std::vector<int> use;
  use.reserve(indices.size());
  for (int i : indices)
    if (i >= 0 && static_cast<std::size_t>(i) < cloud.size() && finite(cloud[static_cast<std::size_t>(i)])) use.push_back(i);
  std::vector<std::vector<int>> out;
  if (use.empty() || !(tolerance_m > 0.0)) return out;
  const auto pc = toPcl(cloud, use);
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(pc);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tolerance_m);
  ec.setMinClusterSize(std::max(1, min_points));
  ec.setMaxClusterSize(std::numeric_limits<int>::max());
  ec.setSearchMethod(tree);
  ec.setInputCloud(pc);
  std::vector<pcl::PointIndices> clusters;
  ec.extract(clusters);
  for (const pcl::PointIndices& c : clusters) {
    std::vector<int> members;
    members.reserve(c.indices.size());
    for (int k : c.indices) members.push_back(use[static_cast<std::size_t>(k)]);
    std::sort(members.begin(), members.end());
    out.push_back(std::move(members));
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return out;
}

struct KdTree::Impl {
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  std::vector<int> index;  // tree point -> cloud index
  std::size_t n = 0;
  mutable std::vector<int> found;
  mutable std::vector<float> dist2;
};

KdTree::KdTree(const Cloud& cloud) : impl_(std::make_unique<Impl>()) {
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (finite(cloud[i])) impl_->index.push_back(static_cast<int>(i));
  impl_->n = impl_->index.size();
  if (impl_->n > 0) impl_->tree.setInputCloud(toPcl(cloud, impl_->index));
}

KdTree::~KdTree() = default;

std::size_t KdTree::size() const { return impl_->n; }

void KdTree::radiusNeighbours(const Eigen::Vector3f& query, double radius_m, int max_neighbours,
                              std::vector<int>& out) const {
  if (impl_->n == 0 || !finite(query) || !(radius_m > 0.0) || max_neighbours <= 0) return;
  const pcl::PointXYZ q(query.x(), query.y(), query.z());
  impl_->tree.radiusSearch(q, radius_m, impl_->found, impl_->dist2, static_cast<unsigned int>(max_neighbours));
  for (int k : impl_->found) out.push_back(impl_->index[static_cast<std::size_t>(k)]);
}

}  // namespace leash::perception
