#pragma once
/// @file ray_caster.h
/// Exact analytic ray casting into a World: ground plane, oriented boxes (slab test in the box
/// frame), vertical cylinders with flat caps, vertical capsules. The static objects sit in a
/// bounding volume hierarchy built once; the dynamic bodies go into a small BVH rebuilt at the start
/// of every batch call from their current positions (O(bodies), no allocation once warmed up).
///
/// Ranges are distances along unit ray directions in metres, in frame W. A ray reports its first
/// surface at range in (0, max_range_m]; surfaces are opaque and one-sided hits from inside an
/// object report its exit face (sensors are not expected to sit inside obstacles).

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "leash/core/camera_intrinsics.h"
#include "leash/core/lidar_description.h"
#include "leash/core/pose.h"
#include "leash/sim/world.h"

namespace leash::sim {

/// A ray in frame W: origin [m] and UNIT direction.
struct Ray {
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction_W = Eigen::Vector3d::UnitX();
};

/// The first surface a ray meets.
struct RayHit {
  double range_m = std::numeric_limits<double>::infinity();  ///< [m]; infinity if nothing within range
  int id = kNoHitId;                                         ///< object id, kGroundId, or kNoHitId
  SemanticClass semantic_class = SemanticClass::kNone;       ///< class of the object hit

  /// True if something was hit.
  bool hit() const { return id != kNoHitId; }
};

/// The unit rays of a pinhole camera's pixel centres in its optical frame C, as structure of arrays
/// (castPinhole's input): pixel i = v * width + u looks along (x[i], y[i], z[i]) = pixelRay(u, v) /
/// |pixelRay(u, v)|, so z[i] is the depth along the optical axis per metre of range.
class PinholeRays {
 public:
  /// The rays of `intrinsics` (assumed valid: CameraIntrinsics::validate).
  explicit PinholeRays(const CameraIntrinsics& intrinsics);
  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  std::size_t size() const { return z_.size(); }
  const double* x() const { return x_.data(); }
  const double* y() const { return y_.data(); }
  const double* z() const { return z_.data(); }

 private:
  CameraIntrinsics intrinsics_;
  std::vector<double> x_, y_, z_;
};

/// The unit directions of a spinning LiDAR's firings in its frame L (castRings's input): firing a of
/// ring r points along (cos el cos az, cos el sin az, sin el) with az = model.azimuthRad(a) and el =
/// model.ringElevationRad(r), each component the product of the stored sines and cosines.
class LidarRays {
 public:
  /// The firings of `model` (assumed valid: LidarDescription::validate).
  explicit LidarRays(const LidarDescription& model);
  const LidarDescription& model() const { return model_; }
  int rings() const { return model_.num_rings; }
  int steps() const { return static_cast<int>(cos_az_.size()); }
  /// Components of firing a of ring r.
  double x(int step, int ring) const { return cos_el_[static_cast<std::size_t>(ring)] * cos_az_[static_cast<std::size_t>(step)]; }
  double y(int step, int ring) const { return cos_el_[static_cast<std::size_t>(ring)] * sin_az_[static_cast<std::size_t>(step)]; }
  double z(int ring) const { return sin_el_[static_cast<std::size_t>(ring)]; }
  /// cos el and sin el of ring r; cos az and sin az of every firing column.
  double cosElevation(int ring) const { return cos_el_[static_cast<std::size_t>(ring)]; }
  double sinElevation(int ring) const { return sin_el_[static_cast<std::size_t>(ring)]; }
  const double* cosAzimuth() const { return cos_az_.data(); }
  const double* sinAzimuth() const { return sin_az_.data(); }

 private:
  LidarDescription model_;
  std::vector<double> cos_el_, sin_el_, cos_az_, sin_az_;
};

/// Ray caster over one World. Holds a reference: the world must outlive the caster. The static
/// geometry of a World is immutable, so the static BVH stays valid; body positions are read at
/// every batch call. Not thread-safe (it reuses internal buffers); use one caster per thread.
class RayCaster {
 public:
  /// Builds the static BVH of `world` (O(n log n) in the number of static objects).
  explicit RayCaster(const World& world);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  /// Casts `n` rays that share the origin `origin_W`; `directions_W[i]` must be unit vectors;
  /// writes `hits[i]`. max_range_m > 0 bounds the search. No heap allocation per ray.
  void castFrom(const Eigen::Vector3d& origin_W, const Eigen::Vector3d* directions_W, std::size_t n,
                double max_range_m, RayHit* hits);
  /// Casts the rays of a pinhole image from the optical frame X_WC (frame C of camera_intrinsics.h in
  /// W): pixel i = v * width + u looks along X_WC.R * (x[i], y[i], z[i]) of `rays` (computed as
  /// Eigen's Matrix3d * Vector3d product computes it); writes `hits[i]`. The hits are the same, bit for
  /// bit, as castFrom gives for X_WC.p and those directions; faster, because each pixel only tests the
  /// objects whose projected bounding volume (one pixel of margin) covers it, found per image row.
  /// No heap allocation once warmed up.
  void castPinhole(const Pose3& X_WC, const PinholeRays& rays, double max_range_m, RayHit* hits);
  /// castPinhole writing each hit's range_m and id only (infinity and kNoHitId where nothing is hit):
  /// what a depth image needs, in half the memory.
  void castPinhole(const Pose3& X_WC, const PinholeRays& rays, double max_range_m, double* range_m, std::int32_t* id);
  /// Casts the firings of a spinning LiDAR from its frame X_WL: firing a of ring r looks along
  /// X_WL.R * its direction in `rays` (as Eigen's product computes it); writes `hits[a * num_rings + r]`
  /// (the order of LidarScan::points). The hits are the same, bit for bit, as castFrom gives for X_WL.p
  /// and those directions; faster, because each ring only tests the objects its elevation can reach,
  /// each over the firing columns of its azimuth range. No heap allocation once warmed up.
  void castRings(const Pose3& X_WL, const LidarRays& rays, double max_range_m, RayHit* hits);
  /// Casts `n` independent rays (unit directions) and writes `hits[i]`.
  void cast(const Ray* rays, std::size_t n, double max_range_m, RayHit* hits);
  /// One ray (a batch of one; prefer the batch calls in loops).
  RayHit castRay(const Ray& ray, double max_range_m);

  /// Number of nodes of the static BVH (for tests and diagnostics).
  std::size_t staticNodeCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace leash::sim
