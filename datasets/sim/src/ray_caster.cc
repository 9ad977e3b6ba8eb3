#include "leash/sim/ray_caster.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace leash::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Directions with a component below this magnitude are treated as parallel to that axis.
constexpr double kParallelEps = 1e-12;

/// A ray prepared for traversal: origin, unit direction, reciprocal direction.
struct PreparedRay {
  double o[3];
  double d[3];
  // Reciprocal direction (parallel components clamped to +-1/kParallelEps). The binned path fills it
  // lazily, at the first axis-aligned box the ray is tested against.
  mutable double inv[3];
  mutable bool inv_ready = false;
  void ensureInverse() const {
    if (inv_ready) return;
    for (int k = 0; k < 3; ++k) {
      const double dk = std::abs(d[k]) < kParallelEps ? std::copysign(kParallelEps, d[k]) : d[k];
      inv[k] = 1.0 / dk;
    }
    inv_ready = true;
  }
};

PreparedRay prepare(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  PreparedRay r;
  for (int k = 0; k < 3; ++k) {
    r.o[k] = o[k];
    r.d[k] = d[k];
  }
  r.ensureInverse();
  return r;
}

struct Aabb {
  double lo[3] = {kInf, kInf, kInf};
  double hi[3] = {-kInf, -kInf, -kInf};
  void grow(const Aabb& b) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], b.lo[k]);
      hi[k] = std::max(hi[k], b.hi[k]);
    }
  }
  double center(int k) const { return 0.5 * (lo[k] + hi[k]); }
};

/// Entry distance of the ray into the box if it overlaps [0, t_max], else infinity.
inline double slabEntry(const Aabb& b, const PreparedRay& r, double t_max) {
  double t0 = 0.0, t1 = t_max;
  for (int k = 0; k < 3; ++k) {
    double ta = (b.lo[k] - r.o[k]) * r.inv[k];
    double tb = (b.hi[k] - r.o[k]) * r.inv[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = ta > t0 ? ta : t0;
    t1 = tb < t1 ? tb : t1;
  }
  return t0 <= t1 ? t0 : kInf;
}

/// A flat BVH: node i is a leaf if count > 0 (items [first, first + count) of `order`), else its
/// children are nodes `first` and `first + 1`.
class Bvh {
 public:
  struct Node {
    Aabb box;
    std::int32_t first = 0;
    std::int32_t count = 0;
  };

  /// Rebuilds over `boxes` (reuses memory).
  void build(const std::vector<Aabb>& boxes) {
    nodes_.clear();
    order_.resize(boxes.size());
    for (std::size_t i = 0; i < boxes.size(); ++i) order_[i] = static_cast<std::int32_t>(i);
    if (boxes.empty()) return;
    nodes_.reserve(2 * boxes.size());
    nodes_.emplace_back();
    buildNode(0, 0, static_cast<std::int32_t>(boxes.size()), boxes);
  }

  /// Visits leaves front to back; `leaf(item, t_max)` tests one item and may lower t_max.
  template <class Leaf>
  void traverse(const PreparedRay& r, double& t_max, Leaf&& leaf) const {
    if (nodes_.empty()) return;
    if (slabEntry(nodes_[0].box, r, t_max) == kInf) return;
    std::int32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[static_cast<std::size_t>(stack[--top])];
      if (n.count > 0) {
        for (std::int32_t i = n.first; i < n.first + n.count; ++i) leaf(order_[static_cast<std::size_t>(i)], t_max);
        continue;
      }
      const std::int32_t a = n.first, b = n.first + 1;
      const double ta = slabEntry(nodes_[static_cast<std::size_t>(a)].box, r, t_max);
      const double tb = slabEntry(nodes_[static_cast<std::size_t>(b)].box, r, t_max);
      // Push the farther child first so the nearer one is popped (and can shorten t_max) first.
      if (ta <= tb) {
        if (tb != kInf) stack[top++] = b;
        if (ta != kInf) stack[top++] = a;
      } else {
        if (ta != kInf) stack[top++] = a;
        stack[top++] = b;
      }
    }
  }

  std::size_t nodeCount() const { return nodes_.size(); }

 private:
  static constexpr std::int32_t kLeafSize = 2;

  void buildNode(std::size_t node, std::int32_t begin, std::int32_t end, const std::vector<Aabb>& boxes) {
    Aabb box, centers;
    for (std::int32_t i = begin; i < end; ++i) {
      const Aabb& b = boxes[static_cast<std::size_t>(order_[static_cast<std::size_t>(i)])];
      box.grow(b);
      Aabb c;
      for (int k = 0; k < 3; ++k) c.lo[k] = c.hi[k] = b.center(k);
      centers.grow(c);
    }
    nodes_[node].box = box;
    if (end - begin <= kLeafSize) {
      nodes_[node].first = begin;
      nodes_[node].count = end - begin;
      return;
    }
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (centers.hi[k] - centers.lo[k] > centers.hi[axis] - centers.lo[axis]) axis = k;
    const std::int32_t mid = begin + (end - begin) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                     [&boxes, axis](std::int32_t x, std::int32_t y) {
                       return boxes[static_cast<std::size_t>(x)].center(axis) <
                              boxes[static_cast<std::size_t>(y)].center(axis);
                     });
    const std::int32_t left = static_cast<std::int32_t>(nodes_.size());
    nodes_.emplace_back();
    nodes_.emplace_back();
    nodes_[node].first = left;
    nodes_[node].count = 0;
    buildNode(static_cast<std::size_t>(left), begin, mid, boxes);
    buildNode(static_cast<std::size_t>(left) + 1, mid, end, boxes);
  }

  std::vector<Node> nodes_;
  std::vector<std::int32_t> order_;
};

// ---- exact intersections: smallest t in (0, t_max) or infinity ----

/// Smaller of the two quadratic roots above 0 that passes `accept`, else infinity.
template <class Accept>
inline double firstRoot(double t_lo, double t_hi, double t_max, Accept&& accept) {
  if (t_lo > 0.0 && t_lo < t_max && accept(t_lo)) return t_lo;
  if (t_hi > 0.0 && t_hi < t_max && accept(t_hi)) return t_hi;
  return kInf;
}

double intersectBox(const Box& b, const PreparedRay& r, double t_max) {
  if (b.sin_yaw == 0.0 && b.cos_yaw == 1.0) {
    // Axis-aligned (walls and most furniture): the slab test with the ray's reciprocal direction,
    // no rotation and no division per box.
    r.ensureInverse();
    double t_near = -kInf, t_far = kInf;
    for (int k = 0; k < 3; ++k) {
      const double o = r.o[k] - b.center_W[k];
      const double h = b.half_size[k];
      if (std::abs(r.d[k]) < kParallelEps) {
        if (o < -h || o > h) return kInf;
        continue;
      }
      double ta = (-h - o) * r.inv[k], tb = (h - o) * r.inv[k];
      if (ta > tb) std::swap(ta, tb);
      t_near = std::max(t_near, ta);
      t_far = std::min(t_far, tb);
      if (t_near > t_far) return kInf;
    }
    return firstRoot(t_near, t_far, t_max, [](double) { return true; });
  }
  const double dx = r.o[0] - b.center_W.x(), dy = r.o[1] - b.center_W.y(), dz = r.o[2] - b.center_W.z();
  const double o[3] = {b.cos_yaw * dx + b.sin_yaw * dy, -b.sin_yaw * dx + b.cos_yaw * dy, dz};
  const double d[3] = {b.cos_yaw * r.d[0] + b.sin_yaw * r.d[1], -b.sin_yaw * r.d[0] + b.cos_yaw * r.d[1], r.d[2]};
  double t_near = -kInf, t_far = kInf;
  for (int k = 0; k < 3; ++k) {
    const double h = b.half_size[k];
    if (std::abs(d[k]) < kParallelEps) {
      if (o[k] < -h || o[k] > h) return kInf;
      continue;
    }
    const double inv = 1.0 / d[k];
    double ta = (-h - o[k]) * inv, tb = (h - o[k]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t_near = std::max(t_near, ta);
    t_far = std::min(t_far, tb);
    if (t_near > t_far) return kInf;
  }
  return firstRoot(t_near, t_far, t_max, [](double) { return true; });
}

/// Hits of the lateral surface of the vertical infinite cylinder of radius rad about (cx, cy),
/// restricted to z in [z0, z1]; returns the first one.
inline double intersectSide(double cx, double cy, double rad, double z0, double z1, const PreparedRay& r,
                            double t_max) {
  const double a = r.d[0] * r.d[0] + r.d[1] * r.d[1];
  if (a < kParallelEps * kParallelEps) return kInf;
  const double ox = r.o[0] - cx, oy = r.o[1] - cy;
  const double b = ox * r.d[0] + oy * r.d[1];
  const double cross = ox * r.d[1] - oy * r.d[0];  // a * (squared distance of the 2D line from the axis)
  const double disc = a * rad * rad - cross * cross;
  if (disc < 0.0) return kInf;
  const double sq = std::sqrt(disc);
  return firstRoot((-b - sq) / a, (-b + sq) / a, t_max, [&](double t) {
    const double z = r.o[2] + t * r.d[2];
    return z >= z0 && z <= z1;
  });
}

/// Hit of the horizontal disk of radius rad about (cx, cy) at height z.
inline double intersectDisk(double cx, double cy, double rad, double z, const PreparedRay& r, double t_max) {
  if (std::abs(r.d[2]) < kParallelEps) return kInf;
  const double t = (z - r.o[2]) / r.d[2];
  if (!(t > 0.0 && t < t_max)) return kInf;
  const double x = r.o[0] + t * r.d[0] - cx, y = r.o[1] + t * r.d[1] - cy;
  return x * x + y * y <= rad * rad ? t : kInf;
}

double intersectCylinder(double cx, double cy, double rad, double z0, double z1, const PreparedRay& r,
                         double t_max) {
  double t = intersectSide(cx, cy, rad, z0, z1, r, t_max);
  t = std::min(t, intersectDisk(cx, cy, rad, z0, r, std::min(t, t_max)));
  t = std::min(t, intersectDisk(cx, cy, rad, z1, r, std::min(t, t_max)));
  return t;
}

inline double intersectSphere(double cx, double cy, double cz, double rad, const PreparedRay& r, double t_max) {
  const double ox = r.o[0] - cx, oy = r.o[1] - cy, oz = r.o[2] - cz;
  const double b = ox * r.d[0] + oy * r.d[1] + oz * r.d[2];
  // Perpendicular offset of the sphere centre from the ray line (better conditioned than b^2 - c).
  const double px = ox - b * r.d[0], py = oy - b * r.d[1], pz = oz - b * r.d[2];
  const double disc = rad * rad - (px * px + py * py + pz * pz);
  if (disc < 0.0) return kInf;
  const double sq = std::sqrt(disc);
  return firstRoot(-b - sq, -b + sq, t_max, [](double) { return true; });
}

double intersectBody(const Body& body, const PreparedRay& r, double t_max) {
  const double cx = body.p_W.x(), cy = body.p_W.y(), rad = body.radius_m;
  if (body.shape == BodyShape::kCylinder) return intersectCylinder(cx, cy, rad, 0.0, body.height_m, r, t_max);
  // Capsule: the union of the side between the sphere centres and the two end spheres. For a ray from
  // outside, the first hit of a union of convex parts is the smallest first hit of the parts; the side
  // restricted to [za, zb] and the full spheres cover the boundary.
  const double za = rad, zb = body.height_m - rad;
  double t = intersectSide(cx, cy, rad, za, zb, r, t_max);
  t = std::min(t, intersectSphere(cx, cy, za, rad, r, std::min(t, t_max)));
  t = std::min(t, intersectSphere(cx, cy, zb, rad, r, std::min(t, t_max)));
  return t;
}

Aabb boxBounds(const Box& b) {
  const double ex = std::abs(b.cos_yaw) * b.half_size.x() + std::abs(b.sin_yaw) * b.half_size.y();
  const double ey = std::abs(b.sin_yaw) * b.half_size.x() + std::abs(b.cos_yaw) * b.half_size.y();
  const double e[3] = {ex, ey, b.half_size.z()};
  Aabb a;
  for (int k = 0; k < 3; ++k) {
    a.lo[k] = b.center_W[k] - e[k];
    a.hi[k] = b.center_W[k] + e[k];
  }
  return a;
}

Aabb columnBounds(double cx, double cy, double rad, double z0, double z1) {
  Aabb a;
  a.lo[0] = cx - rad;
  a.hi[0] = cx + rad;
  a.lo[1] = cy - rad;
  a.hi[1] = cy + rad;
  a.lo[2] = z0;
  a.hi[2] = z1;
  return a;
}

/// Static item index: boxes first, then cylinders.
struct StaticItem {
  bool is_box;
  std::int32_t index;
};

/// Monotone stand-in for atan2 (the "diamond angle"): [0, 4) counter-clockwise from +x, no trig.
inline double pseudoAngle(double x, double y) {
  if (y >= 0) return x >= 0 ? y / (x + y) : 1.0 - x / (y - x);
  return x < 0 ? 2.0 - y / (-x - y) : 3.0 + x / (x - y);
}

/// Number of azimuth bins of the per-origin candidate lists (~0.35 deg each).
constexpr int kAzimuthBins = 1024;
/// Batches from one origin at least this large use the azimuth bins (castPinhole: image rows) instead of
/// the BVH.
constexpr std::size_t kBinnedBatchMin = 256;
/// Most rays per group of castFrom's binned path.
constexpr int kRayBlock = 64;
/// castPinhole clips objects at this depth in front of the camera [m] to bound their projection.
constexpr double kClipDepthM = 0.02;
/// castPinhole's margin around an object's projection [pixels]: far more than any rounding.
constexpr double kMarginPx = 1.0;

/// One candidate of a ray batch: the object's smallest horizontal distance from the origin, its height
/// range, and its slot in the batch's prepared objects.
struct BinEntry {
  double d_min;       ///< smallest horizontal distance of the object's footprint from the origin [m]
  double z_lo, z_hi;  ///< height range of the object [m]
  std::int32_t slot;  ///< index into Impl::prepared
};

/// An object prepared for rays from one origin o: the terms of its exact test that depend on o only,
/// computed once per batch with the same operations as intersectBox / intersectCylinder /
/// intersectBody, so that the prepared tests return the same bits as those.
struct PreparedObject {
  enum class Kind : std::uint8_t { kAxisBox, kYawedBox, kCylinder, kCapsule };
  Kind kind = Kind::kAxisBox;
  bool inside[3] = {false, false, false};  ///< boxes: o lies within the slab of axis k (box frame)
  int id = kNoHitId;
  SemanticClass semantic_class = SemanticClass::kNone;
  double lo[3] = {0.0, 0.0, 0.0};  ///< boxes: -h_k - o_k (o in the box frame)
  double hi[3] = {0.0, 0.0, 0.0};  ///< boxes: h_k - o_k
  double cos_yaw = 1.0, sin_yaw = 0.0;  ///< yawed boxes
  double cx = 0.0, cy = 0.0, rad = 0.0;  ///< columns: axis position and radius [m]
  double z0 = 0.0, z1 = 0.0;  ///< columns: height range of the side (capsule: between the sphere centres) [m]
  double ox = 0.0, oy = 0.0;  ///< columns: o.x - cx, o.y - cy
  double w0 = 0.0, w1 = 0.0;  ///< cylinder: z0 - o.z, z1 - o.z (cap planes); capsule: o.z - z0, o.z - z1
};

/// Rays from one origin as structure of arrays (views into RayStore): the unit of work of the batch
/// paths. The per-ray terms are computed in vectorised passes (their divisions and square roots
/// pipeline), then each candidate object is tested against a range of the rays in turn (object-major:
/// the object's terms stay in registers and the dispatch on its kind happens once per range).
struct RaySoa {
  double* d0;     ///< unit direction, x
  double* d1;     ///< unit direction, y
  double* d2;     ///< unit direction, z
  double* h2;     ///< d0^2 + d1^2
  double* inv_h;  ///< 1 / sqrt(h2): ray length per metre of horizontal travel
  double* slope;  ///< d2 * inv_h: height gained per metre of horizontal travel
  double* inv0;   ///< 1 / d0 (the reciprocal of PreparedRay where |d0| >= kParallelEps, the only place it is read)
  double* inv1;   ///< 1 / d1
  double* inv2;   ///< 1 / d2
  double* t_max;  ///< range of the first hit so far (the search limit if none) [m]
  int* winner;    ///< what it hit: kNoWinner, kGroundWinner, or the slot of a prepared object
};

/// RaySoa::winner of a ray that has hit nothing so far.
constexpr int kNoWinner = -2;
/// RaySoa::winner of a ray whose first hit so far is the ground.
constexpr int kGroundWinner = -1;

/// Storage of a RaySoa for up to `capacity` rays.
class RayStore {
 public:
  RaySoa reserve(std::size_t capacity) {
    if (capacity > capacity_) {
      buf_.assign(10 * capacity, 0.0);
      winner_.assign(capacity, kNoWinner);
      capacity_ = capacity;
    }
    double* b = buf_.data();
    const std::size_t c = capacity_;
    return {b, b + c, b + 2 * c, b + 3 * c, b + 4 * c, b + 5 * c, b + 6 * c, b + 7 * c, b + 8 * c, b + 9 * c,
            winner_.data()};
  }

 private:
  std::size_t capacity_ = 0;
  std::vector<double> buf_;
  std::vector<int> winner_;
};

using ArrayMap = Eigen::Map<Eigen::ArrayXd>;

/// Rays [j0, j1) of `a` (directions filled) start with the ground hit as their first hit (groundTest:
/// the plane z = 0 where `ground`, at range in (0, t_limit)), else t_limit and no winner.
inline void prepareGround(RaySoa& a, int j0, int j1, double o_z, bool ground, double t_limit) {
  if (j1 <= j0) return;
  std::fill(a.t_max + j0, a.t_max + j1, t_limit);
  std::fill(a.winner + j0, a.winner + j1, kNoWinner);
  if (!ground) return;
  // Only a ray heading towards the plane (d.z of the other sign than o.z) meets it at t > 0: the
  // division is needed from the first such ray to the last one only.
  const auto towards = [o_z](double d2) { return o_z > 0.0 ? d2 < 0.0 : (o_z < 0.0 && d2 > 0.0); };
  while (j0 < j1 && !towards(a.d2[j0])) ++j0;
  while (j1 > j0 && !towards(a.d2[j1 - 1])) --j1;
  const Eigen::Index n = j1 - j0;
  if (n <= 0) return;
  ArrayMap(a.t_max + j0, n) = Eigen::ArrayXd::Constant(n, -o_z) / ArrayMap(a.d2 + j0, n);  // where z = 0
  for (int j = j0; j < j1; ++j) {
    const double t = a.t_max[j];
    const bool on_ground = (std::abs(a.d2[j]) >= kParallelEps) & (t > 0.0) & (t < t_limit);
    a.t_max[j] = on_ground ? t : t_limit;
    a.winner[j] = on_ground ? kGroundWinner : kNoWinner;
  }
}

/// inv_h and slope of rays [j0, j1) of `a` (h2 filled).
inline void prepareHorizontal(RaySoa& a, int j0, int j1) {
  const Eigen::Index n = j1 - j0;
  if (n <= 0) return;
  ArrayMap inv_h(a.inv_h + j0, n);
  inv_h = ArrayMap(a.h2 + j0, n).sqrt().inverse();
  ArrayMap(a.slope + j0, n) = ArrayMap(a.d2 + j0, n) * inv_h;
}

/// The reciprocal directions of rays [j0, j1) of `a`.
inline void prepareInverse(RaySoa& a, int j0, int j1) {
  const double* __restrict d0 = a.d0;
  const double* __restrict d1 = a.d1;
  const double* __restrict d2 = a.d2;
  double* __restrict inv0 = a.inv0;
  double* __restrict inv1 = a.inv1;
  double* __restrict inv2 = a.inv2;
  for (int j = j0; j < j1; ++j) {
    inv0[j] = 1.0 / d0[j];
    inv1[j] = 1.0 / d1[j];
    inv2[j] = 1.0 / d2[j];
  }
}

/// a.d = R (x, y, z) and a.h2 for rays [0, n) given as structure of arrays. The sums are in the order
/// of Eigen's Matrix3d * Vector3d product (rows 0 and 1: (r0 x + r1 y) + r2 z, row 2: r0 x + (r1 y +
/// r2 z); the bit-for-bit tests of castPinhole and castRings against castFrom check it), so these are
/// the very rays R * v that castFrom would be given.
inline void rotateRays(const Eigen::Matrix3d& R, const double* __restrict x, const double* __restrict y,
                       const double* __restrict z, int n, RaySoa& a) {
  const double r00 = R(0, 0), r01 = R(0, 1), r02 = R(0, 2), r10 = R(1, 0), r11 = R(1, 1), r12 = R(1, 2);
  const double r20 = R(2, 0), r21 = R(2, 1), r22 = R(2, 2);
  // The sensor's arrays and RayStore's are distinct (restrict lets the compiler vectorise).
  double* __restrict d0 = a.d0;
  double* __restrict d1 = a.d1;
  double* __restrict d2 = a.d2;
  double* __restrict h2 = a.h2;
  for (int j = 0; j < n; ++j) {
    const double e0 = (r00 * x[j] + r01 * y[j]) + r02 * z[j];
    const double e1 = (r10 * x[j] + r11 * y[j]) + r12 * z[j];
    d0[j] = e0;
    d1[j] = e1;
    d2[j] = r20 * x[j] + (r21 * y[j] + r22 * z[j]);
    h2[j] = e0 * e0 + e1 * e1;
  }
}

/// One ray as the prepared tests read it: origin, direction and (axis-aligned boxes) reciprocal direction.
struct SoaRay {
  const double* o;
  double d[3];
  double inv[3];
};

/// preparedAxisBox for a ray (nearly) parallel to a face: the slab test with its early exits.
double preparedAxisBoxParallel(const PreparedObject& p, const SoaRay& r, double t_max) {
  double t_near = -kInf, t_far = kInf;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(r.d[k]) < kParallelEps) {
      if (!p.inside[k]) return kInf;
      continue;
    }
    double ta = p.lo[k] * r.inv[k], tb = p.hi[k] * r.inv[k];
    if (ta > tb) std::swap(ta, tb);
    t_near = std::max(t_near, ta);
    t_far = std::min(t_far, tb);
    if (t_near > t_far) return kInf;
  }
  return firstRoot(t_near, t_far, t_max, [](double) { return true; });
}

/// intersectBox for an axis-aligned prepared box: the same values as its slab loop, without branches
/// but the final ones (t_near > t_far at the end iff at some axis of the loop).
inline double preparedAxisBox(const PreparedObject& p, const SoaRay& r, double t_max) {
  if (std::abs(r.d[0]) < kParallelEps || std::abs(r.d[1]) < kParallelEps || std::abs(r.d[2]) < kParallelEps)
    return preparedAxisBoxParallel(p, r, t_max);
  double t_near = -kInf, t_far = kInf;
  for (int k = 0; k < 3; ++k) {
    const double ta = p.lo[k] * r.inv[k], tb = p.hi[k] * r.inv[k];
    const bool swap = ta > tb;
    t_near = std::max(t_near, swap ? tb : ta);
    t_far = std::min(t_far, swap ? ta : tb);
  }
  if (t_near > t_far) return kInf;
  return firstRoot(t_near, t_far, t_max, [](double) { return true; });
}

inline double preparedYawedBox(const PreparedObject& p, const SoaRay& r, double t_max) {
  const double d[3] = {p.cos_yaw * r.d[0] + p.sin_yaw * r.d[1], -p.sin_yaw * r.d[0] + p.cos_yaw * r.d[1], r.d[2]};
  double t_near = -kInf, t_far = kInf;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < kParallelEps) {
      if (!p.inside[k]) return kInf;
      continue;
    }
    const double inv = 1.0 / d[k];
    double ta = p.lo[k] * inv, tb = p.hi[k] * inv;
    if (ta > tb) std::swap(ta, tb);
    t_near = std::max(t_near, ta);
    t_far = std::min(t_far, tb);
    if (t_near > t_far) return kInf;
  }
  return firstRoot(t_near, t_far, t_max, [](double) { return true; });
}

/// intersectSide for a prepared column; a = d0^2 + d1^2 of the ray.
inline double preparedSide(const PreparedObject& p, const SoaRay& r, double a, double t_max) {
  if (a < kParallelEps * kParallelEps) return kInf;
  const double b = p.ox * r.d[0] + p.oy * r.d[1];
  const double cross = p.ox * r.d[1] - p.oy * r.d[0];
  const double disc = a * p.rad * p.rad - cross * cross;
  if (disc < 0.0) return kInf;
  const double sq = std::sqrt(disc);
  // firstRoot((-b - sq) / a, (-b + sq) / a, ...), the second division only when the first root fails.
  const auto accept = [&](double t) {
    const double z = r.o[2] + t * r.d[2];
    return t > 0.0 && t < t_max && z >= p.z0 && z <= p.z1;
  };
  const double t_lo = (-b - sq) / a;
  if (accept(t_lo)) return t_lo;
  const double t_hi = (-b + sq) / a;
  return accept(t_hi) ? t_hi : kInf;
}

/// intersectDisk for a prepared cylinder's cap; w = cap height - o.z.
inline double preparedDisk(const PreparedObject& p, double w, const SoaRay& r, double t_max) {
  if (std::abs(r.d[2]) < kParallelEps) return kInf;
  const double t = w / r.d[2];
  if (!(t > 0.0 && t < t_max)) return kInf;
  const double x = r.o[0] + t * r.d[0] - p.cx, y = r.o[1] + t * r.d[1] - p.cy;
  return x * x + y * y <= p.rad * p.rad ? t : kInf;
}

/// intersectSphere for a prepared capsule's end sphere; oz = o.z - centre height.
inline double preparedSphere(const PreparedObject& p, double oz, const SoaRay& r, double t_max) {
  const double b = p.ox * r.d[0] + p.oy * r.d[1] + oz * r.d[2];
  const double px = p.ox - b * r.d[0], py = p.oy - b * r.d[1], pz = oz - b * r.d[2];
  const double disc = p.rad * p.rad - (px * px + py * py + pz * pz);
  if (disc < 0.0) return kInf;
  const double sq = std::sqrt(disc);
  return firstRoot(-b - sq, -b + sq, t_max, [](double) { return true; });
}

/// Tests candidate `e` (prepared object p) against rays [j0, j1) of `a`, exactly as the ray-by-ray loop
/// over a candidate list does: a ray skips it if it is farther than the ray's hit so far (then so is
/// every later candidate of the list: the ray-by-ray loop stops there) or if the ray passes above it
/// while climbing or below it while descending. `test(r, j, t_max)` is the exact test.
template <class Test>
inline void testRange(const BinEntry& e, const double* o, RaySoa& a, int j0, int j1, Test&& test) {
  SoaRay r;
  r.o = o;
  for (int j = j0; j < j1; ++j) {
    const double t_max = a.t_max[j];
    if (e.d_min * a.inv_h[j] >= t_max) continue;
    const double slope = a.slope[j];
    const double z = o[2] + e.d_min * slope;
    if ((slope >= 0.0 && z > e.z_hi) || (slope <= 0.0 && z < e.z_lo)) continue;
    r.d[0] = a.d0[j];
    r.d[1] = a.d1[j];
    r.d[2] = a.d2[j];
    const double t = test(r, j, t_max);
    if (t < t_max) {
      a.t_max[j] = t;
      a.winner[j] = e.slot;
    }
  }
}

/// Tests candidate `e` against rays [j0, j1) of `a` (testRange with the test of the object's kind).
/// The axis-aligned box test needs prepareInverse for those rays.
inline void testObject(const BinEntry& e, const PreparedObject& p, const double* o, RaySoa& a, int j0, int j1) {
  switch (p.kind) {
    case PreparedObject::Kind::kAxisBox:
      testRange(e, o, a, j0, j1, [&](SoaRay& r, int j, double t_max) {
        r.inv[0] = a.inv0[j];
        r.inv[1] = a.inv1[j];
        r.inv[2] = a.inv2[j];
        return preparedAxisBox(p, r, t_max);
      });
      break;
    case PreparedObject::Kind::kYawedBox:
      testRange(e, o, a, j0, j1, [&](const SoaRay& r, int, double t_max) { return preparedYawedBox(p, r, t_max); });
      break;
    case PreparedObject::Kind::kCylinder:
      testRange(e, o, a, j0, j1, [&](const SoaRay& r, int j, double t_max) {
        double t = preparedSide(p, r, a.h2[j], t_max);
        t = std::min(t, preparedDisk(p, p.w0, r, std::min(t, t_max)));
        return std::min(t, preparedDisk(p, p.w1, r, std::min(t, t_max)));
      });
      break;
    case PreparedObject::Kind::kCapsule:
      testRange(e, o, a, j0, j1, [&](const SoaRay& r, int j, double t_max) {
        double t = preparedSide(p, r, a.h2[j], t_max);
        // An end sphere the ray's height range on (0, min(t, t_max)) stays clear of cannot be hit
        // (1 nm of margin): skipping its test changes nothing.
        const auto reachable = [&](double z_centre, double limit) {
          const double z_end = r.o[2] + limit * r.d[2];
          return !(std::max(r.o[2], z_end) < z_centre - p.rad - 1e-9 || std::min(r.o[2], z_end) > z_centre + p.rad + 1e-9);
        };
        if (reachable(p.z0, std::min(t, t_max))) t = std::min(t, preparedSphere(p, p.w0, r, std::min(t, t_max)));
        if (reachable(p.z1, std::min(t, t_max))) t = std::min(t, preparedSphere(p, p.w1, r, std::min(t, t_max)));
        return t;
      });
      break;
  }
}

/// Where an object can appear in a pinhole image: nowhere, anywhere, or within a convex polygon.
struct ImageHull {
  enum class State { kEmpty, kFull, kPolygon };
  State state = State::kEmpty;
  int n = 0;            ///< polygon vertices (counter-clockwise in pixel coordinates), <= 20
  double x[20], y[20];  ///< [pixels]: u = fx x_C / z_C + cx, v = fy y_C / z_C + cy
  int v0 = 0, v1 = -1;  ///< the rows it can touch (with the margin)

  /// Columns [u0, u1] of row v within kMarginPx of the polygon (u0 > u1 if none); not for kEmpty.
  void rowSpan(int v, int width, int& u0, int& u1) const {
    if (state == State::kFull) {
      u0 = 0;
      u1 = width - 1;
      return;
    }
    // x extent of the polygon within the strip |y - v| <= margin, from its edges clipped to the strip.
    const double y0 = v - kMarginPx, y1 = v + kMarginPx;
    double x_lo = kInf, x_hi = -kInf;
    for (int i = 0; i < n; ++i) {
      const int k = i + 1 < n ? i + 1 : 0;
      const double ya = y[i], yb = y[k];
      if ((ya < y0 && yb < y0) || (ya > y1 && yb > y1)) continue;
      double s0 = 0.0, s1 = 1.0;
      if (ya != yb) {
        const double sa = (y0 - ya) / (yb - ya), sb = (y1 - ya) / (yb - ya);
        s0 = std::max(0.0, std::min(sa, sb));
        s1 = std::min(1.0, std::max(sa, sb));
      }
      const double xa = x[i] + s0 * (x[k] - x[i]), xb = x[i] + s1 * (x[k] - x[i]);
      x_lo = std::min({x_lo, xa, xb});
      x_hi = std::max({x_hi, xa, xb});
    }
    u0 = 0;
    u1 = -1;
    if (!(x_lo <= x_hi)) return;
    const double lo = std::ceil(std::clamp(x_lo - kMarginPx, -1.0, static_cast<double>(width)));
    const double hi = std::floor(std::clamp(x_hi + kMarginPx, -1.0, static_cast<double>(width)));
    u0 = std::max(0, static_cast<int>(lo));
    u1 = std::min(width - 1, static_cast<int>(hi));
  }
};

/// Where an object can appear among the firings of a spinning LiDAR (castRings).
struct RingExtent {
  double el_lo = 0.0, el_hi = 0.0;  ///< elevations (sensor frame) a firing must have to reach it [rad]
  bool all_azimuths = true;         ///< every firing column, else columns a_lo .. a_hi (modulo the turn)
  int a_lo = 0, a_hi = -1;
};

/// castRings's margin on an object's azimuth and elevation range [rad]: far more than any rounding.
constexpr double kAngleMarginRad = 1e-6;

/// Counter-clockwise convex hull of points (x[i], y[i]), i < n (Andrew's monotone chain), into `hull`.
void convexHull(int n, const double* px, const double* py, ImageHull& hull) {
  int order[20];
  for (int i = 0; i < n; ++i) order[i] = i;
  std::sort(order, order + n, [&](int a, int b) { return px[a] < px[b] || (px[a] == px[b] && py[a] < py[b]); });
  const auto cross = [&](int o, int a, int b) {
    return (px[a] - px[o]) * (py[b] - py[o]) - (py[a] - py[o]) * (px[b] - px[o]);
  };
  int h[41];
  int k = 0;
  for (int i = 0; i < n; ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], order[i]) <= 0.0) --k;
    h[k++] = order[i];
  }
  for (int i = n - 2, lower = k + 1; i >= 0; --i) {
    while (k >= lower && cross(h[k - 2], h[k - 1], order[i]) <= 0.0) --k;
    h[k++] = order[i];
  }
  hull.n = std::max(1, k - 1);  // the last point repeats the first
  for (int i = 0; i < hull.n; ++i) hull.x[i] = px[h[i]], hull.y[i] = py[h[i]];
}

}  // namespace

struct RayCaster::Impl {
  const World& world;
  std::vector<StaticItem> items;
  Bvh static_bvh;
  Bvh body_bvh;
  std::vector<Aabb> scratch_bounds;
  // Per-origin azimuth bins (castFrom): entries of bin b are bin_entries[bin_start[b] .. bin_start[b+1]),
  // sorted by d_min (the order of `spans`). Rebuilt per batch, memory reused.
  std::vector<std::int32_t> bin_start;
  std::vector<BinEntry> bin_entries;
  std::vector<std::int32_t> fill_;
  struct Span {
    BinEntry entry;
    int first_bin, last_bin;  ///< inclusive, may wrap (first > last); first < 0: every bin
  };
  std::vector<Span> spans;
  /// Every object (static items first, then bodies) prepared for the batch's origin; BinEntry::slot.
  std::vector<PreparedObject> prepared;
  RayStore rays_;
  // castPinhole: each span's image hull, and one row's candidates (span index, first and last column).
  std::vector<ImageHull> hulls_;
  struct RowCandidate {
    std::size_t span;
    int u0, u1;
  };
  std::vector<RowCandidate> row_;
  std::vector<int> vertical_;
  std::vector<Eigen::Vector3d> small_dirs_;
  std::vector<RayHit> small_hits_;
  /// castFrom's binned path: each ray's azimuth bin (-1: cast alone), the start of each bin's rays in
  /// `by_bin_`, and the ray indices ordered by bin (in their given order within a bin).
  std::vector<std::int32_t> ray_bin_, bin_first_;
  std::vector<std::uint32_t> by_bin_;
  std::vector<RingExtent> rings_;  ///< castRings: each span's extent among the firings
  std::vector<double> ring_x_, ring_y_, ring_z_;  ///< castRings: one ring's directions in L
  /// castPinhole / castRings: the RayHit of each RaySoa::winner + 2 (its range aside).
  std::vector<RayHit> hit_of_winner_;

  /// Fills hit_of_winner_ for the prepared objects.
  void prepareHitTable() {
    hit_of_winner_.resize(prepared.size() + 2);
    hit_of_winner_[0] = RayHit{};
    hit_of_winner_[1].id = kGroundId;
    hit_of_winner_[1].semantic_class = SemanticClass::kGround;
    for (std::size_t s = 0; s < prepared.size(); ++s) {
      hit_of_winner_[s + 2].id = prepared[s].id;
      hit_of_winner_[s + 2].semantic_class = prepared[s].semantic_class;
    }
  }

  /// The RayHit of a ray whose first hit is at range t [m] on `winner` (RaySoa::winner), by table.
  RayHit tableHit(double t, int winner) const {
    RayHit hit = hit_of_winner_[static_cast<std::size_t>(winner + 2)];
    hit.range_m = winner == kNoWinner ? kInf : t;
    return hit;
  }

  explicit Impl(const World& w) : world(w) {
    std::vector<Aabb> bounds;
    for (std::size_t i = 0; i < w.boxes().size(); ++i) {
      items.push_back({true, static_cast<std::int32_t>(i)});
      bounds.push_back(boxBounds(w.boxes()[i]));
    }
    for (std::size_t i = 0; i < w.cylinders().size(); ++i) {
      const Cylinder& c = w.cylinders()[i];
      items.push_back({false, static_cast<std::int32_t>(i)});
      bounds.push_back(columnBounds(c.p_W.x(), c.p_W.y(), c.radius_m, c.z_min_m, c.z_max_m));
    }
    static_bvh.build(bounds);
    bin_start.resize(kAzimuthBins + 1);
  }

  void refreshBodies() {
    const auto& bodies = world.bodies();
    scratch_bounds.resize(bodies.size());
    for (std::size_t i = 0; i < bodies.size(); ++i)
      scratch_bounds[i] = columnBounds(bodies[i].p_W.x(), bodies[i].p_W.y(), bodies[i].radius_m, 0.0,
                                       bodies[i].height_m);
    body_bvh.build(scratch_bounds);
  }

  /// Exact test of one item (static >= 0, body < 0); lowers t_max and records the hit.
  inline void testItem(std::int32_t item, const PreparedRay& r, double& t_max, int& best_id,
                       SemanticClass& best_class) const {
    if (item < 0) {
      const Body& b = world.bodies()[static_cast<std::size_t>(-(item + 1))];
      const double t = intersectBody(b, r, t_max);
      if (t < t_max) t_max = t, best_id = b.id, best_class = b.semantic_class;
      return;
    }
    const StaticItem& it = items[static_cast<std::size_t>(item)];
    if (it.is_box) {
      const Box& b = world.boxes()[static_cast<std::size_t>(it.index)];
      const double t = intersectBox(b, r, t_max);
      if (t < t_max) t_max = t, best_id = b.id, best_class = b.semantic_class;
    } else {
      const Cylinder& c = world.cylinders()[static_cast<std::size_t>(it.index)];
      const double t = intersectCylinder(c.p_W.x(), c.p_W.y(), c.radius_m, c.z_min_m, c.z_max_m, r, t_max);
      if (t < t_max) t_max = t, best_id = c.id, best_class = c.semantic_class;
    }
  }

  /// Ground first (it bounds t_max cheaply); returns the search bound.
  /// `t_limit` = searchLimit(max_range_m).
  inline double groundTest(const PreparedRay& r, double t_limit, int& best_id, SemanticClass& best_class) const {
    double t_max = t_limit;
    if (world.hasGround() && std::abs(r.d[2]) >= kParallelEps) {
      const double t = -r.o[2] / r.d[2];
      if (t > 0.0 && t < t_max) {
        t_max = t;
        best_id = kGroundId;
        best_class = SemanticClass::kGround;
      }
    }
    return t_max;
  }

  static RayHit makeHit(double t_max, int best_id, SemanticClass best_class) {
    RayHit hit;
    if (best_id != kNoHitId) {
      hit.range_m = t_max;
      hit.id = best_id;
      hit.semantic_class = best_class;
    }
    return hit;
  }

  /// Search slightly beyond max_range so that a hit exactly at max range is kept (t < t_max is strict).
  static double searchLimit(double max_range_m) { return std::nextafter(max_range_m, kInf); }

  /// BVH path (any ray; needs r.inv). Requires refreshBodies() for the current body positions.
  RayHit castOne(const PreparedRay& r, double t_limit) const {
    int best_id = kNoHitId;
    SemanticClass best_class = SemanticClass::kNone;
    double t_max = groundTest(r, t_limit, best_id, best_class);
    static_bvh.traverse(r, t_max, [&](std::int32_t item, double& tm) { testItem(item, r, tm, best_id, best_class); });
    body_bvh.traverse(r, t_max,
                      [&](std::int32_t item, double& tm) { testItem(-(item + 1), r, tm, best_id, best_class); });
    return makeHit(t_max, best_id, best_class);
  }

  /// Angular interval of a footprint seen from o, as bins; first_bin < 0 if o is inside (or on) it.
  static void binsOf(double o_x, double o_y, double c_x, double c_y, double half_angle_or_neg, Span& span,
                     const Eigen::Vector2d* corners, int num_corners) {
    if (half_angle_or_neg < 0.0) {
      span.first_bin = -1;
      return;
    }
    const double phi_c = std::atan2(c_y - o_y, c_x - o_x);
    double lo = -half_angle_or_neg, hi = half_angle_or_neg;
    for (int k = 0; k < num_corners; ++k) {
      double a = std::atan2(corners[k].y() - o_y, corners[k].x() - o_x) - phi_c;
      if (a > kPi_) a -= 2 * kPi_;
      if (a < -kPi_) a += 2 * kPi_;
      lo = std::min(lo, a);
      hi = std::max(hi, a);
    }
    if (hi - lo >= kPi_) {  // a footprint this close covers a half plane: be conservative
      span.first_bin = -1;
      return;
    }
    const auto bin = [](double angle) {
      const int b = static_cast<int>(pseudoAngle(std::cos(angle), std::sin(angle)) * (kAzimuthBins / 4.0));
      return std::min(b, kAzimuthBins - 1);
    };
    // One bin of margin on each side absorbs rounding of the angles.
    span.first_bin = (bin(phi_c + lo) + kAzimuthBins - 1) % kAzimuthBins;
    span.last_bin = (bin(phi_c + hi) + 1) % kAzimuthBins;
  }

  static constexpr double kPi_ = 3.14159265358979323846;

  /// Every object (static and dynamic) seen from origin o: `spans` sorted by d_min (with their azimuth
  /// bins if `with_bins`) and `prepared`. Slots: static item i is slot i, body j slot items.size() + j.
  void buildSpans(const Eigen::Vector3d& o, bool with_bins) {
    spans.clear();
    const double ox = o.x(), oy = o.y();
    const auto& boxes = world.boxes();
    const auto& bodies = world.bodies();
    prepared.resize(items.size() + bodies.size());
    for (std::size_t i = 0; i < items.size(); ++i) {
      Span s;
      s.entry.slot = static_cast<std::int32_t>(i);
      s.first_bin = s.last_bin = -1;
      if (items[i].is_box) {
        const Box& b = boxes[static_cast<std::size_t>(items[i].index)];
        // Origin in the box frame, clamped to the footprint: horizontal distance to the footprint.
        const double dx = ox - b.center_W.x(), dy = oy - b.center_W.y();
        const double lx = b.cos_yaw * dx + b.sin_yaw * dy, ly = -b.sin_yaw * dx + b.cos_yaw * dy;
        const double ex = std::max(0.0, std::abs(lx) - b.half_size.x());
        const double ey = std::max(0.0, std::abs(ly) - b.half_size.y());
        s.entry.d_min = std::sqrt(ex * ex + ey * ey);
        s.entry.z_lo = b.center_W.z() - b.half_size.z();
        s.entry.z_hi = b.center_W.z() + b.half_size.z();
        if (with_bins) {
          Eigen::Vector2d corners[4];
          int k = 0;
          for (const double sx : {-1.0, 1.0})
            for (const double sy : {-1.0, 1.0}) {
              const double cx = sx * b.half_size.x(), cy = sy * b.half_size.y();
              corners[k++] = Eigen::Vector2d(b.center_W.x() + b.cos_yaw * cx - b.sin_yaw * cy,
                                             b.center_W.y() + b.sin_yaw * cx + b.cos_yaw * cy);
            }
          binsOf(ox, oy, b.center_W.x(), b.center_W.y(), s.entry.d_min > 1e-6 ? 0.0 : -1.0, s, corners, 4);
        }
        prepareBox(b, o, prepared[i]);
      } else {
        const Cylinder& c = world.cylinders()[static_cast<std::size_t>(items[i].index)];
        addColumn(ox, oy, c.p_W.x(), c.p_W.y(), c.radius_m, c.z_min_m, c.z_max_m, s, with_bins);
        prepareColumn(c.id, c.semantic_class, PreparedObject::Kind::kCylinder, c.p_W.x(), c.p_W.y(), c.radius_m,
                      c.z_min_m, c.z_max_m, o, prepared[i]);
      }
      spans.push_back(s);
    }
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const Body& b = bodies[i];
      Span s;
      s.entry.slot = static_cast<std::int32_t>(items.size() + i);
      s.first_bin = s.last_bin = -1;
      addColumn(ox, oy, b.p_W.x(), b.p_W.y(), b.radius_m, 0.0, b.height_m, s, with_bins);
      PreparedObject& p = prepared[items.size() + i];
      if (b.shape == BodyShape::kCylinder)
        prepareColumn(b.id, b.semantic_class, PreparedObject::Kind::kCylinder, b.p_W.x(), b.p_W.y(), b.radius_m, 0.0,
                      b.height_m, o, p);
      else
        prepareColumn(b.id, b.semantic_class, PreparedObject::Kind::kCapsule, b.p_W.x(), b.p_W.y(), b.radius_m,
                      b.radius_m, b.height_m - b.radius_m, o, p);
      spans.push_back(s);
    }
    std::sort(spans.begin(), spans.end(), [](const Span& a, const Span& b) { return a.entry.d_min < b.entry.d_min; });
  }

  static void prepareBox(const Box& b, const Eigen::Vector3d& o, PreparedObject& p) {
    p.id = b.id;
    p.semantic_class = b.semantic_class;
    double ob[3];
    if (b.sin_yaw == 0.0 && b.cos_yaw == 1.0) {
      p.kind = PreparedObject::Kind::kAxisBox;
      for (int k = 0; k < 3; ++k) ob[k] = o[k] - b.center_W[k];
    } else {
      p.kind = PreparedObject::Kind::kYawedBox;
      p.cos_yaw = b.cos_yaw;
      p.sin_yaw = b.sin_yaw;
      const double dx = o[0] - b.center_W.x(), dy = o[1] - b.center_W.y(), dz = o[2] - b.center_W.z();
      ob[0] = b.cos_yaw * dx + b.sin_yaw * dy;
      ob[1] = -b.sin_yaw * dx + b.cos_yaw * dy;
      ob[2] = dz;
    }
    for (int k = 0; k < 3; ++k) {
      const double h = b.half_size[k];
      p.lo[k] = -h - ob[k];
      p.hi[k] = h - ob[k];
      p.inside[k] = !(ob[k] < -h || ob[k] > h);
    }
  }

  /// A vertical column at (cx, cy) with radius rad whose side spans [z0, z1] (a capsule's: between its
  /// sphere centres).
  static void prepareColumn(int id, SemanticClass cls, PreparedObject::Kind kind, double cx, double cy, double rad,
                            double z0, double z1, const Eigen::Vector3d& o, PreparedObject& p) {
    p.kind = kind;
    p.id = id;
    p.semantic_class = cls;
    p.cx = cx;
    p.cy = cy;
    p.rad = rad;
    p.z0 = z0;
    p.z1 = z1;
    p.ox = o[0] - cx;
    p.oy = o[1] - cy;
    if (kind == PreparedObject::Kind::kCylinder) {
      p.w0 = z0 - o[2];
      p.w1 = z1 - o[2];
    } else {
      p.w0 = o[2] - z0;
      p.w1 = o[2] - z1;
    }
  }

  /// Builds the azimuth bins of every object (static and dynamic) seen from origin o.
  void buildBins(const Eigen::Vector3d& o) {
    buildSpans(o, true);
    std::fill(bin_start.begin(), bin_start.end(), 0);
    forEachBin([this](int b, const BinEntry&) { ++bin_start[static_cast<std::size_t>(b) + 1]; });
    for (int b = 0; b < kAzimuthBins; ++b) bin_start[static_cast<std::size_t>(b) + 1] += bin_start[static_cast<std::size_t>(b)];
    bin_entries.resize(static_cast<std::size_t>(bin_start.back()));
    fill_.assign(bin_start.begin(), bin_start.end() - 1);
    forEachBin([this](int b, const BinEntry& e) { bin_entries[static_cast<std::size_t>(fill_[static_cast<std::size_t>(b)]++)] = e; });
  }

  template <class F>
  void forEachBin(F&& f) const {
    for (const Span& s : spans) {
      if (s.first_bin < 0) {
        for (int b = 0; b < kAzimuthBins; ++b) f(b, s.entry);
      } else {
        for (int b = s.first_bin;; b = (b + 1) % kAzimuthBins) {
          f(b, s.entry);
          if (b == s.last_bin) break;
        }
      }
    }
  }

  static void addColumn(double ox, double oy, double cx, double cy, double rad, double z0, double z1, Span& s,
                        bool with_bins) {
    const double dist = std::hypot(cx - ox, cy - oy);
    s.entry.d_min = std::max(0.0, dist - rad);
    s.entry.z_lo = z0;
    s.entry.z_hi = z1;
    // Exact half angle asin(r / d) of the circle; inside (or nearly): every bin.
    if (with_bins)
      binsOf(ox, oy, cx, cy, dist > rad * (1.0 + 1e-9) + 1e-9 ? std::asin(std::min(1.0, rad / dist)) : -1.0, s,
             nullptr, 0);
  }

  /// Casts rays [0, m) of `a` (directions and h2 filled, every h2 >= 1e-12) from origin o against the
  /// candidates [e, end), sorted by d_min: the same, bit for bit, as testing each ray against the list
  /// in order with groundTest first. Leaves the hits in a.t_max / a.winner.
  void castList(const Eigen::Vector3d& o, double t_limit, const BinEntry* e, const BinEntry* end, RaySoa& a,
                int m) const {
    prepareGround(a, 0, m, o.z(), world.hasGround(), t_limit);
    if (e != end) prepareHorizontal(a, 0, m);
    bool inverse_ready = false;
    for (; e != end; ++e) {
      const PreparedObject& p = prepared[static_cast<std::size_t>(e->slot)];
      if (p.kind == PreparedObject::Kind::kAxisBox && !inverse_ready) {
        prepareInverse(a, 0, m);
        inverse_ready = true;
      }
      testObject(*e, p, o.data(), a, 0, m);
    }
  }

  /// The 8 corners (bit 0: x, bit 1: y, bit 2: z) of a convex volume around the object in `slot`, and a
  /// lower bound of the object's distance from o [m]: a box's own corners; for a column, the square
  /// prism around it with two faces perpendicular to the horizontal line of sight from o (its
  /// silhouette is the column's but for the height of the caps).
  void objectCorners(std::int32_t slot, const Eigen::Vector3d& o, Eigen::Vector3d corners[8], double& dist) const {
    Aabb a;
    if (static_cast<std::size_t>(slot) < items.size() && items[static_cast<std::size_t>(slot)].is_box) {
      const Box& b = world.boxes()[static_cast<std::size_t>(items[static_cast<std::size_t>(slot)].index)];
      for (int c = 0; c < 8; ++c) {
        const double sx = (c & 1) ? b.half_size.x() : -b.half_size.x();
        const double sy = (c & 2) ? b.half_size.y() : -b.half_size.y();
        const double sz = (c & 4) ? b.half_size.z() : -b.half_size.z();
        corners[c] = Eigen::Vector3d(b.center_W.x() + b.cos_yaw * sx - b.sin_yaw * sy,
                                     b.center_W.y() + b.sin_yaw * sx + b.cos_yaw * sy, b.center_W.z() + sz);
      }
      a = boxBounds(b);
    } else {
      const PreparedObject& p = prepared[static_cast<std::size_t>(slot)];
      const double z_lo = p.kind == PreparedObject::Kind::kCapsule ? p.z0 - p.rad : p.z0;
      const double z_hi = p.kind == PreparedObject::Kind::kCapsule ? p.z1 + p.rad : p.z1;
      a = columnBounds(p.cx, p.cy, p.rad, z_lo, z_hi);
      // Unit horizontal line of sight (any direction if o is on the axis), and its normal.
      double nx = p.cx - o.x(), ny = p.cy - o.y();
      const double len = std::hypot(nx, ny);
      if (len > 1e-9) {
        nx /= len, ny /= len;
      } else {
        nx = 1.0, ny = 0.0;
      }
      // The square's half diagonal is rad sqrt(2); inflate it slightly against rounding.
      const double r = p.rad * (1.0 + 1e-9);
      for (int c = 0; c < 8; ++c) {
        const double s = (c & 1) ? r : -r, t = (c & 2) ? r : -r;
        corners[c] = Eigen::Vector3d(p.cx + s * nx - t * ny, p.cy + s * ny + t * nx, (c & 4) ? z_hi : z_lo);
      }
    }
    double d2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double e = std::max({0.0, a.lo[k] - o[k], o[k] - a.hi[k]});
      d2 += e * e;
    }
    dist = std::sqrt(d2);
  }

  /// Where the object in `slot` can appear in image K seen from X_WC (R_CW = X_WC.R^T): the projection
  /// of its bounding volume clipped at depth kClipDepthM; the whole image if the object comes within
  /// near_m of the camera (where a pixel ray is still shallower than the clip depth).
  void imageHull(std::int32_t slot, const Pose3& X_WC, const Eigen::Matrix3d& R_CW, const CameraIntrinsics& K,
                 double near_m, ImageHull& hull) const {
    Eigen::Vector3d corners[8];
    double dist = 0.0;
    objectCorners(slot, X_WC.p, corners, dist);
    if (!(dist >= near_m)) {
      hull.state = ImageHull::State::kFull;
      hull.v0 = 0;
      hull.v1 = K.height - 1;
      return;
    }
    Eigen::Vector3d q[8];
    for (int c = 0; c < 8; ++c) q[c] = R_CW * (corners[c] - X_WC.p);
    double px[20], py[20];
    int n = 0;
    const auto add = [&](const Eigen::Vector3d& p) {
      px[n] = K.fx * (p.x() / p.z()) + K.cx;
      py[n] = K.fy * (p.y() / p.z()) + K.cy;
      ++n;
    };
    for (int c = 0; c < 8; ++c) {
      if (q[c].z() >= kClipDepthM) add(q[c]);
      for (int k = 0; k < 3; ++k) {
        const int c2 = c | (1 << k);
        if (c2 == c) continue;  // each edge once, from its corner with bit k clear
        if ((q[c].z() >= kClipDepthM) == (q[c2].z() >= kClipDepthM)) continue;
        const double s = (kClipDepthM - q[c].z()) / (q[c2].z() - q[c].z());
        Eigen::Vector3d p = q[c] + s * (q[c2] - q[c]);
        p.z() = kClipDepthM;
        add(p);
      }
    }
    if (n == 0) {  // wholly behind the clip plane: no pixel ray reaches it
      hull.state = ImageHull::State::kEmpty;
      return;
    }
    convexHull(n, px, py, hull);
    double y_lo = kInf, y_hi = -kInf, x_lo = kInf, x_hi = -kInf;
    for (int i = 0; i < hull.n; ++i) {
      y_lo = std::min(y_lo, hull.y[i]);
      y_hi = std::max(y_hi, hull.y[i]);
      x_lo = std::min(x_lo, hull.x[i]);
      x_hi = std::max(x_hi, hull.x[i]);
    }
    const double w = K.width, h = K.height;
    if (x_hi + kMarginPx < 0.0 || x_lo - kMarginPx > w - 1 || y_hi + kMarginPx < 0.0 || y_lo - kMarginPx > h - 1) {
      hull.state = ImageHull::State::kEmpty;
      return;
    }
    hull.state = ImageHull::State::kPolygon;
    hull.v0 = std::max(0, static_cast<int>(std::ceil(std::max(-1.0, y_lo - kMarginPx))));
    hull.v1 = std::min(K.height - 1, static_cast<int>(std::floor(std::min(h, y_hi + kMarginPx))));
  }

  /// Where the object in `slot` can appear among the firings of a spinning LiDAR at X_WL (R_LW =
  /// X_WL.R^T) with `steps` firings per turn: its elevation range seen from the sensor and the firing
  /// columns of its azimuth range (every column if its footprint in the sensor's x-y plane comes close
  /// to the spin axis), both conservative by kAngleMarginRad.
  void ringExtent(std::int32_t slot, const Pose3& X_WL, const Eigen::Matrix3d& R_LW, int steps, RingExtent& ex) const {
    Eigen::Vector3d corners[8];
    double dist = 0.0;
    objectCorners(slot, X_WL.p, corners, dist);
    ex.all_azimuths = true;
    ex.el_lo = -kInf;
    ex.el_hi = kInf;
    if (!(dist > 1e-6)) return;  // at (or in) the sensor: every firing
    double px[8], py[8], pz[8], sx = 0.0, sy = 0.0;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d q = R_LW * (corners[c] - X_WL.p);
      px[c] = q.x(), py[c] = q.y(), pz[c] = q.z();
      sx += q.x(), sy += q.y();
    }
    double rho_max = 0.0, rho_min = 0.0, z_min = kInf, z_max = -kInf, lo = kInf, hi = -kInf;
    bool near_axis = false;
    const double theta_c = std::atan2(sy, sx);
    for (int c = 0; c < 8; ++c) {
      const double rho = std::hypot(px[c], py[c]);
      rho_max = std::max(rho_max, rho);
      z_min = std::min(z_min, pz[c]);
      z_max = std::max(z_max, pz[c]);
      near_axis |= rho < 1e-9;
      double rel = std::atan2(py[c], px[c]) - theta_c;
      if (rel > kPi_) rel -= 2 * kPi_;
      if (rel < -kPi_) rel += 2 * kPi_;
      lo = std::min(lo, rel);
      hi = std::max(hi, rel);
    }
    // Directions within an arc narrower than a half turn: the footprint's hull misses the axis and
    // its azimuths are exactly that arc (extremes at corners); its nearest point is on a hull edge.
    if (!near_axis && hi - lo < kPi_ - 1e-6) {
      ex.all_azimuths = false;
      const double per_rad = steps / (2 * kPi_);
      ex.a_lo = static_cast<int>(std::ceil((theta_c + lo - kAngleMarginRad) * per_rad));
      ex.a_hi = static_cast<int>(std::floor((theta_c + hi + kAngleMarginRad) * per_rad));
      ImageHull hull;
      convexHull(8, px, py, hull);
      rho_min = kInf;
      for (int i = 0; i < hull.n; ++i) {
        const int k = i + 1 < hull.n ? i + 1 : 0;
        const double ex_ = hull.x[k] - hull.x[i], ey_ = hull.y[k] - hull.y[i];
        const double len2 = ex_ * ex_ + ey_ * ey_;
        const double s = len2 > 0.0 ? std::clamp(-(hull.x[i] * ex_ + hull.y[i] * ey_) / len2, 0.0, 1.0) : 0.0;
        rho_min = std::min(rho_min, std::hypot(hull.x[i] + s * ex_, hull.y[i] + s * ey_));
      }
      rho_min = std::max(0.0, rho_min * (1.0 - 1e-9) - 1e-12);
    }
    // Elevation atan2(z, rho) over the volume: at most the top's at the nearest horizontal distance (at
    // the farthest if the top is below the sensor), at least the bottom's likewise.
    ex.el_hi = (z_max >= 0.0 ? std::atan2(z_max, rho_min) : std::atan2(z_max, rho_max)) + kAngleMarginRad;
    ex.el_lo = (z_min <= 0.0 ? std::atan2(z_min, rho_min) : std::atan2(z_min, rho_max)) - kAngleMarginRad;
  }

  /// castPinhole, writing through `out` (HitOut or RangeIdOut): out.row(im, first index, rays, count)
  /// for a row's grid-cast rays, out.one(index, hit) for each ray cast otherwise.
  template <class Out>
  void castPinhole(RayCaster& caster, const Pose3& X_WC, const PinholeRays& rays, double max_range_m, Out& out);
};

PinholeRays::PinholeRays(const CameraIntrinsics& intrinsics) : intrinsics_(intrinsics) {
  const std::size_t n = static_cast<std::size_t>(intrinsics.width) * static_cast<std::size_t>(intrinsics.height);
  x_.resize(n);
  y_.resize(n);
  z_.resize(n);
  for (int v = 0; v < intrinsics.height; ++v)
    for (int u = 0; u < intrinsics.width; ++u) {
      const Eigen::Vector3d ray = intrinsics.pixelRay(u, v);
      const Eigen::Vector3d unit = ray / ray.norm();
      const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(intrinsics.width) + static_cast<std::size_t>(u);
      x_[i] = unit.x();
      y_[i] = unit.y();
      z_[i] = unit.z();
    }
}

LidarRays::LidarRays(const LidarDescription& model) : model_(model) {
  const int steps = model.azimuthSteps();
  for (int r = 0; r < model.num_rings; ++r) {
    const double el = model.ringElevationRad(r);
    cos_el_.push_back(std::cos(el));
    sin_el_.push_back(std::sin(el));
  }
  for (int a = 0; a < steps; ++a) {
    const double az = model.azimuthRad(a);
    cos_az_.push_back(std::cos(az));
    sin_az_.push_back(std::sin(az));
  }
}

RayCaster::RayCaster(const World& world) : impl_(std::make_unique<Impl>(world)) {}
RayCaster::~RayCaster() = default;

void RayCaster::castFrom(const Eigen::Vector3d& origin_W, const Eigen::Vector3d* directions_W, std::size_t n,
                         double max_range_m, RayHit* hits) {
  impl_->refreshBodies();
  const double t_limit = Impl::searchLimit(max_range_m);
  if (n < kBinnedBatchMin) {
    for (std::size_t i = 0; i < n; ++i) hits[i] = impl_->castOne(prepare(origin_W, directions_W[i]), t_limit);
    return;
  }
  Impl& im = *impl_;
  im.buildBins(origin_W);
  im.prepareHitTable();
  // The rays grouped by azimuth bin (a stable counting sort): a group is up to kRayBlock rays of one
  // bin, however the caller ordered them (a detector's sample grid crosses bins along its rows). Each
  // ray's hit does not depend on its group.
  im.ray_bin_.resize(n);
  im.by_bin_.resize(n);
  im.bin_first_.assign(kAzimuthBins + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& d = directions_W[i];
    if (d.x() * d.x() + d.y() * d.y() < 1e-12) {  // (near) vertical: no azimuth
      hits[i] = im.castOne(prepare(origin_W, d), t_limit);
      im.ray_bin_[i] = -1;
      continue;
    }
    const int b = std::min(static_cast<int>(pseudoAngle(d.x(), d.y()) * (kAzimuthBins / 4.0)), kAzimuthBins - 1);
    im.ray_bin_[i] = b;
    ++im.bin_first_[static_cast<std::size_t>(b) + 1];
  }
  for (int b = 0; b < kAzimuthBins; ++b) im.bin_first_[b + 1] += im.bin_first_[b];
  const std::size_t binned = static_cast<std::size_t>(im.bin_first_[kAzimuthBins]);
  {
    std::int32_t* next = im.bin_first_.data();  // advanced to each bin's end, then restored below
    for (std::size_t i = 0; i < n; ++i) {
      const std::int32_t b = im.ray_bin_[i];
      if (b >= 0) im.by_bin_[static_cast<std::size_t>(next[b]++)] = static_cast<std::uint32_t>(i);
    }
    for (int b = kAzimuthBins; b > 0; --b) next[b] = next[b - 1];
    next[0] = 0;
  }
  RaySoa a = im.rays_.reserve(kRayBlock);
  std::size_t index[kRayBlock];
  const BinEntry* entries = im.bin_entries.data();
  const std::int32_t* bin_start = im.bin_start.data();
  std::size_t k = 0;
  while (k < binned) {
    const std::size_t bin = static_cast<std::size_t>(im.ray_bin_[im.by_bin_[k]]);
    const std::size_t group_end =
        std::min(static_cast<std::size_t>(im.bin_first_[bin + 1]), k + static_cast<std::size_t>(kRayBlock));
    int m = 0;
    for (; k < group_end; ++k, ++m) {
      const std::size_t i = im.by_bin_[k];
      const Eigen::Vector3d& d = directions_W[i];
      index[m] = i;
      a.d0[m] = d.x();
      a.d1[m] = d.y();
      a.d2[m] = d.z();
      a.h2[m] = d.x() * d.x() + d.y() * d.y();
    }
    im.castList(origin_W, t_limit, entries + bin_start[bin], entries + bin_start[bin + 1], a, m);
    for (int j = 0; j < m; ++j) hits[index[j]] = im.tableHit(a.t_max[j], a.winner[j]);
  }
}

template <class Out>
void RayCaster::Impl::castPinhole(RayCaster& caster, const Pose3& X_WC, const PinholeRays& rays, double max_range_m,
                                  Out& out) {
  const CameraIntrinsics& intrinsics = rays.intrinsics();
  const int width = intrinsics.width, height = intrinsics.height;
  const std::size_t n = rays.size();
  const Eigen::Matrix3d& R_WC = X_WC.R;
  Impl& im = *this;
  if (n < kBinnedBatchMin) {
    std::vector<Eigen::Vector3d>& dirs = im.small_dirs_;
    dirs.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      dirs[i].noalias() = R_WC * Eigen::Vector3d(rays.x()[i], rays.y()[i], rays.z()[i]);
    im.small_hits_.resize(n);
    caster.castFrom(X_WC.p, dirs.data(), n, max_range_m, im.small_hits_.data());
    for (std::size_t i = 0; i < n; ++i) out.one(i, im.small_hits_[i]);
    return;
  }
  im.refreshBodies();
  const double t_limit = Impl::searchLimit(max_range_m);
  const Eigen::Vector3d& o = X_WC.p;
  im.buildSpans(o, false);
  // The shallowest pixel ray (an image corner) has z_C = min_dirz per metre of range: a hit shallower
  // than kClipDepthM is nearer than kClipDepthM / min_dirz.
  const double x_max = std::max(std::abs(intrinsics.cx), std::abs(width - 1 - intrinsics.cx)) / intrinsics.fx;
  const double y_max = std::max(std::abs(intrinsics.cy), std::abs(height - 1 - intrinsics.cy)) / intrinsics.fy;
  const double min_dirz = 1.0 / std::sqrt(1.0 + x_max * x_max + y_max * y_max);
  const double near_m = kClipDepthM / min_dirz * (1.0 + 1e-6) + 1e-9;
  const Eigen::Matrix3d R_CW = X_WC.R.transpose();
  im.prepareHitTable();
  im.hulls_.resize(im.spans.size());
  for (std::size_t s = 0; s < im.spans.size(); ++s) im.imageHull(im.spans[s].entry.slot, X_WC, R_CW, intrinsics, near_m, im.hulls_[s]);

  RaySoa a = im.rays_.reserve(static_cast<std::size_t>(width));
  const bool ground = im.world.hasGround();
  for (int v = 0; v < height; ++v) {
    const std::size_t row = static_cast<std::size_t>(v) * static_cast<std::size_t>(width);
    // The candidates of this row, in the order of `spans`, each with the columns it can reach; the
    // columns any candidate reaches and those any axis-aligned box reaches.
    im.row_.clear();
    int any_u0 = width, any_u1 = -1, box_u0 = width, box_u1 = -1;
    for (std::size_t s = 0; s < im.spans.size(); ++s) {
      const ImageHull& hull = im.hulls_[s];
      if (hull.state == ImageHull::State::kEmpty || v < hull.v0 || v > hull.v1) continue;
      int u0, u1;
      hull.rowSpan(v, width, u0, u1);
      if (u0 > u1) continue;
      im.row_.push_back({s, u0, u1});
      any_u0 = std::min(any_u0, u0);
      any_u1 = std::max(any_u1, u1);
      if (im.prepared[static_cast<std::size_t>(im.spans[s].entry.slot)].kind == PreparedObject::Kind::kAxisBox) {
        box_u0 = std::min(box_u0, u0);
        box_u1 = std::max(box_u1, u1);
      }
    }
    rotateRays(R_WC, rays.x() + row, rays.y() + row, rays.z() + row, width, a);
    im.vertical_.clear();
    if ((ArrayMap(a.h2, width) < 1e-12).any())
      for (int u = 0; u < width; ++u)
        if (a.h2[u] < 1e-12) im.vertical_.push_back(u);
    prepareGround(a, 0, width, o.z(), ground, t_limit);
    prepareHorizontal(a, any_u0, any_u1 + 1);
    prepareInverse(a, box_u0, box_u1 + 1);
    for (const Impl::RowCandidate& c : im.row_) {
      const BinEntry& e = im.spans[c.span].entry;
      testObject(e, im.prepared[static_cast<std::size_t>(e.slot)], o.data(), a, c.u0, c.u1 + 1);
    }
    out.row(im, row, a, width);
    for (const int u : im.vertical_) {  // (near) vertical: the BVH, as castFrom does
      const Eigen::Vector3d d = Eigen::Vector3d(a.d0[u], a.d1[u], a.d2[u]);
      out.one(row + static_cast<std::size_t>(u), im.castOne(prepare(o, d), t_limit));
    }
  }
}

namespace {

/// castPinhole's output as RayHits.
struct HitOut {
  RayHit* hits;
  void one(std::size_t i, const RayHit& h) { hits[i] = h; }
  template <class Im>
  void row(const Im& im, std::size_t first, const RaySoa& a, int n) {
    for (int u = 0; u < n; ++u) hits[first + static_cast<std::size_t>(u)] = im.tableHit(a.t_max[u], a.winner[u]);
  }
};

/// castPinhole's output as ranges and ids.
struct RangeIdOut {
  double* range_m;
  std::int32_t* id;
  void one(std::size_t i, const RayHit& h) {
    range_m[i] = h.range_m;
    id[i] = h.id;
  }
  template <class Im>
  void row(const Im& im, std::size_t first, const RaySoa& a, int n) {
    const RayHit* table = im.hit_of_winner_.data() + 2;
    for (int u = 0; u < n; ++u) {
      const int w = a.winner[u];
      range_m[first + static_cast<std::size_t>(u)] = w == kNoWinner ? kInf : a.t_max[u];
      id[first + static_cast<std::size_t>(u)] = table[w].id;
    }
  }
};

}  // namespace

void RayCaster::castPinhole(const Pose3& X_WC, const PinholeRays& rays, double max_range_m, RayHit* hits) {
  HitOut out{hits};
  impl_->castPinhole(*this, X_WC, rays, max_range_m, out);
}

void RayCaster::castPinhole(const Pose3& X_WC, const PinholeRays& rays, double max_range_m, double* range_m,
                            std::int32_t* id) {
  RangeIdOut out{range_m, id};
  impl_->castPinhole(*this, X_WC, rays, max_range_m, out);
}

void RayCaster::castRings(const Pose3& X_WL, const LidarRays& rays, double max_range_m, RayHit* hits) {
  const LidarDescription& model = rays.model();
  const int rings = rays.rings(), steps = rays.steps();
  const std::size_t n = static_cast<std::size_t>(rings) * static_cast<std::size_t>(steps);
  const Eigen::Matrix3d& R_WL = X_WL.R;
  Impl& im = *impl_;
  const auto at = [rings](int step, int ring) {
    return static_cast<std::size_t>(step) * static_cast<std::size_t>(rings) + static_cast<std::size_t>(ring);
  };
  if (n < kBinnedBatchMin) {
    std::vector<Eigen::Vector3d>& dirs = im.small_dirs_;
    dirs.resize(n);
    for (int r = 0; r < rings; ++r)
      for (int u = 0; u < steps; ++u) dirs[at(u, r)].noalias() = R_WL * Eigen::Vector3d(rays.x(u, r), rays.y(u, r), rays.z(r));
    castFrom(X_WL.p, dirs.data(), n, max_range_m, hits);
    return;
  }
  im.refreshBodies();
  const double t_limit = Impl::searchLimit(max_range_m);
  const Eigen::Vector3d& o = X_WL.p;
  im.buildSpans(o, false);
  const Eigen::Matrix3d R_LW = R_WL.transpose();
  im.prepareHitTable();
  im.rings_.resize(im.spans.size());
  for (std::size_t s = 0; s < im.spans.size(); ++s) im.ringExtent(im.spans[s].entry.slot, X_WL, R_LW, steps, im.rings_[s]);

  RaySoa a = im.rays_.reserve(static_cast<std::size_t>(steps));
  im.ring_x_.resize(static_cast<std::size_t>(steps));
  im.ring_y_.resize(static_cast<std::size_t>(steps));
  im.ring_z_.resize(static_cast<std::size_t>(steps));
  const bool ground = im.world.hasGround();
  for (int r = 0; r < rings; ++r) {
    const double el = model.ringElevationRad(r);
    // Near the spin axis a firing's azimuth is lost in rounding: no azimuth culling there.
    const bool azimuth_culling = std::cos(el) > 1e-3;
    // The candidates of this ring, in the order of `spans`, each with the columns it can reach (up to
    // two ranges where its azimuths wrap).
    im.row_.clear();
    int any_u0 = steps, any_u1 = -1, box_u0 = steps, box_u1 = -1;
    const auto add = [&](std::size_t s, int u0, int u1) {
      im.row_.push_back({s, u0, u1});
      any_u0 = std::min(any_u0, u0);
      any_u1 = std::max(any_u1, u1);
      if (im.prepared[static_cast<std::size_t>(im.spans[s].entry.slot)].kind == PreparedObject::Kind::kAxisBox) {
        box_u0 = std::min(box_u0, u0);
        box_u1 = std::max(box_u1, u1);
      }
    };
    for (std::size_t s = 0; s < im.spans.size(); ++s) {
      const RingExtent& ex = im.rings_[s];
      if (!(el >= ex.el_lo && el <= ex.el_hi)) continue;
      if (ex.all_azimuths || !azimuth_culling || ex.a_hi - ex.a_lo + 1 >= steps) {
        add(s, 0, steps - 1);
        continue;
      }
      const int lo = ((ex.a_lo % steps) + steps) % steps, len = ex.a_hi - ex.a_lo + 1;
      if (len <= 0) continue;
      if (lo + len <= steps) {
        add(s, lo, lo + len - 1);
      } else {
        add(s, lo, steps - 1);
        add(s, 0, lo + len - 1 - steps);
      }
    }
    // The ring's directions in L (products as LidarRays defines them), then rotated.
    using ConstMap = Eigen::Map<const Eigen::ArrayXd>;
    ArrayMap(im.ring_x_.data(), steps) = ConstMap(rays.cosAzimuth(), steps) * rays.cosElevation(r);
    ArrayMap(im.ring_y_.data(), steps) = ConstMap(rays.sinAzimuth(), steps) * rays.cosElevation(r);
    std::fill(im.ring_z_.begin(), im.ring_z_.end(), rays.z(r));
    rotateRays(R_WL, im.ring_x_.data(), im.ring_y_.data(), im.ring_z_.data(), steps, a);
    im.vertical_.clear();
    if ((ArrayMap(a.h2, steps) < 1e-12).any())
      for (int u = 0; u < steps; ++u)
        if (a.h2[u] < 1e-12) im.vertical_.push_back(u);
    prepareGround(a, 0, steps, o.z(), ground, t_limit);
    prepareHorizontal(a, any_u0, any_u1 + 1);
    prepareInverse(a, box_u0, box_u1 + 1);
    for (const Impl::RowCandidate& c : im.row_) {
      const BinEntry& e = im.spans[c.span].entry;
      testObject(e, im.prepared[static_cast<std::size_t>(e.slot)], o.data(), a, c.u0, c.u1 + 1);
    }
    for (int u = 0; u < steps; ++u) hits[at(u, r)] = im.tableHit(a.t_max[u], a.winner[u]);
    for (const int u : im.vertical_) {  // (near) vertical: the BVH, as castFrom does
      const Eigen::Vector3d d = Eigen::Vector3d(a.d0[u], a.d1[u], a.d2[u]);
      hits[at(u, r)] = im.castOne(prepare(o, d), t_limit);
    }
  }
}

void RayCaster::cast(const Ray* rays, std::size_t n, double max_range_m, RayHit* hits) {
  impl_->refreshBodies();
  const double t_limit = Impl::searchLimit(max_range_m);
  for (std::size_t i = 0; i < n; ++i) hits[i] = impl_->castOne(prepare(rays[i].origin_W, rays[i].direction_W), t_limit);
}

RayHit RayCaster::castRay(const Ray& ray, double max_range_m) {
  RayHit hit;
  cast(&ray, 1, max_range_m, &hit);
  return hit;
}

std::size_t RayCaster::staticNodeCount() const { return impl_->static_bvh.nodeCount(); }

}  // namespace leash::sim
