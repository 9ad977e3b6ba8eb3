#include "leash/sim/ray_caster.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace leash::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Directions with a component below this magnitude are treated as parallel to that axis.
constexpr double kParallelEps = 1e-12;

/// A ray prepared for traversal: origin, unit direction, reciprocal direction.
struct PreparedRay {
  double o[3];
  double d[3];
  double inv[3];
};

PreparedRay prepare(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  PreparedRay r;
  for (int k = 0; k < 3; ++k) {
    r.o[k] = o[k];
    r.d[k] = d[k];
    const double dk = std::abs(d[k]) < kParallelEps ? std::copysign(kParallelEps, d[k]) : d[k];
    r.inv[k] = 1.0 / dk;
  }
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

}  // namespace

struct RayCaster::Impl {
  const World& world;
  std::vector<StaticItem> items;
  Bvh static_bvh;
  Bvh body_bvh;
  std::vector<Aabb> scratch_bounds;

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
  }

  void refreshBodies() {
    const auto& bodies = world.bodies();
    scratch_bounds.resize(bodies.size());
    for (std::size_t i = 0; i < bodies.size(); ++i)
      scratch_bounds[i] = columnBounds(bodies[i].p_W.x(), bodies[i].p_W.y(), bodies[i].radius_m, 0.0,
                                       bodies[i].height_m);
    body_bvh.build(scratch_bounds);
  }

  RayHit castOne(const PreparedRay& r, double max_range_m) const {
    // Search slightly beyond max_range so that a hit exactly at max range is kept (t < t_max is strict).
    double t_max = std::nextafter(max_range_m, kInf);
    int best_id = kNoHitId;
    SemanticClass best_class = SemanticClass::kNone;
    if (world.hasGround() && std::abs(r.d[2]) >= kParallelEps) {
      const double t = -r.o[2] / r.d[2];
      if (t > 0.0 && t < t_max) {
        t_max = t;
        best_id = kGroundId;
        best_class = SemanticClass::kGround;
      }
    }
    const auto& boxes = world.boxes();
    const auto& cylinders = world.cylinders();
    static_bvh.traverse(r, t_max, [&](std::int32_t item, double& tm) {
      const StaticItem& it = items[static_cast<std::size_t>(item)];
      if (it.is_box) {
        const Box& b = boxes[static_cast<std::size_t>(it.index)];
        const double t = intersectBox(b, r, tm);
        if (t < tm) {
          tm = t;
          best_id = b.id;
          best_class = b.semantic_class;
        }
      } else {
        const Cylinder& c = cylinders[static_cast<std::size_t>(it.index)];
        const double t = intersectCylinder(c.p_W.x(), c.p_W.y(), c.radius_m, c.z_min_m, c.z_max_m, r, tm);
        if (t < tm) {
          tm = t;
          best_id = c.id;
          best_class = c.semantic_class;
        }
      }
    });
    const auto& bodies = world.bodies();
    body_bvh.traverse(r, t_max, [&](std::int32_t item, double& tm) {
      const Body& b = bodies[static_cast<std::size_t>(item)];
      const double t = intersectBody(b, r, tm);
      if (t < tm) {
        tm = t;
        best_id = b.id;
        best_class = b.semantic_class;
      }
    });
    RayHit hit;
    if (best_id != kNoHitId) {
      hit.range_m = t_max;
      hit.id = best_id;
      hit.semantic_class = best_class;
    }
    return hit;
  }
};

RayCaster::RayCaster(const World& world) : impl_(std::make_unique<Impl>(world)) {}
RayCaster::~RayCaster() = default;

void RayCaster::castFrom(const Eigen::Vector3d& origin_W, const Eigen::Vector3d* directions_W, std::size_t n,
                         double max_range_m, RayHit* hits) {
  impl_->refreshBodies();
  for (std::size_t i = 0; i < n; ++i) hits[i] = impl_->castOne(prepare(origin_W, directions_W[i]), max_range_m);
}

void RayCaster::cast(const Ray* rays, std::size_t n, double max_range_m, RayHit* hits) {
  impl_->refreshBodies();
  for (std::size_t i = 0; i < n; ++i)
    hits[i] = impl_->castOne(prepare(rays[i].origin_W, rays[i].direction_W), max_range_m);
}

RayHit RayCaster::castRay(const Ray& ray, double max_range_m) {
  RayHit hit;
  cast(&ray, 1, max_range_m, &hit);
  return hit;
}

std::size_t RayCaster::staticNodeCount() const { return impl_->static_bvh.nodeCount(); }

}  // namespace leash::sim
