#include "leash/mapping/occupancy_map.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>

#include "depth_pyramid.h"
#include "morton.h"

namespace leash::mapping {
namespace {

using internal::compactBits3;
using internal::DepthBounds;
using internal::DepthPyramid;
using internal::mortonEncode;

constexpr std::uint8_t kOccupied = 1;
constexpr std::uint8_t kObstacle = 2;
constexpr std::uint8_t kSaturated = 4;

/// Block indices lie in (-kKeyHalfRange, kKeyHalfRange) per axis, packed in 21 bits each.
constexpr std::int64_t kKeyHalfRange = std::int64_t{1} << 20;
/// Nodes below this height that may reach out of the image are not split (a free update needs the
/// whole node in view); 2 leaves the outermost 1-2 leaves of the view to other images.
constexpr int kMinPartialHeight = 2;
/// Depths closer than this to the optical centre's plane cannot be projected [m].
constexpr double kMinProjectableZ = 1e-3;
/// The free pass starts from cells at least this wide [m], so that occluded and unseen space is
/// skipped wholesale before single blocks are looked up, and at most kFreePassStartCells of them
/// per axis span the frustum (whatever the range), at most kMaxFreePassLevels above the blocks.
constexpr double kFreePassStartEdgeM = 1.0;
constexpr double kFreePassStartCells = 16.0;
constexpr int kMaxFreePassLevels = 16;

/// floor(a / 2^s): C++17 leaves >> of a negative number to the implementation; g++ and clang shift
/// arithmetically (the floor), which the static_assert checks.
constexpr std::int64_t floorShift(std::int64_t a, int s) { return a >> s; }
static_assert(floorShift(-1, 3) == -1 && floorShift(-9, 3) == -2, "arithmetic right shift expected");

/// floor and ceil of a double in (-kFastRoundRange, kFastRoundRange), inline (std::floor is a libm
/// call without SSE4.1): truncation of x shifted positive. Values within kFastRoundRange * 2^-52 of
/// an integer may round to it.
constexpr double kFastRoundRange = 134217728.0;  // 2^27
inline std::int64_t fastFloor(double x) {
  return static_cast<std::int64_t>(x + kFastRoundRange) - static_cast<std::int64_t>(kFastRoundRange);
}
inline std::int64_t fastCeil(double x) {
  return static_cast<std::int64_t>(kFastRoundRange) - static_cast<std::int64_t>(kFastRoundRange - x);
}

bool inKeyRange(const Eigen::Matrix<std::int64_t, 3, 1>& b) {
  return (b.array() > -kKeyHalfRange).all() && (b.array() < kKeyHalfRange).all();
}

std::uint64_t packKey(std::int64_t x, std::int64_t y, std::int64_t z) {
  return (static_cast<std::uint64_t>(x + kKeyHalfRange) << 42) | (static_cast<std::uint64_t>(y + kKeyHalfRange) << 21) |
         static_cast<std::uint64_t>(z + kKeyHalfRange);
}

Eigen::Vector3i unpackKey(std::uint64_t key) {
  const std::uint64_t mask = (std::uint64_t{1} << 21) - 1;
  return {static_cast<int>(static_cast<std::int64_t>((key >> 42) & mask) - kKeyHalfRange),
          static_cast<int>(static_cast<std::int64_t>((key >> 21) & mask) - kKeyHalfRange),
          static_cast<int>(static_cast<std::int64_t>(key & mask) - kKeyHalfRange)};
}

struct KeyHash {
  std::size_t operator()(std::uint64_t k) const {
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdULL;
    k ^= k >> 33;
    return static_cast<std::size_t>(k);
  }
};

std::int16_t quantize(double log_odds) { return static_cast<std::int16_t>(std::lround(log_odds * kLogOddsScale)); }

/// Distance from p to the nearest point of the cube of centre c and half edge h.
double nearestDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& c, double h) {
  return ((p - c).cwiseAbs().array() - h).max(0.0).matrix().norm();
}

/// Offset of child k (Morton order) from its parent's centre, in units of a quarter of the parent's edge.
Eigen::Vector3d childSign(int k) {
  return {(k & 1) ? 1.0 : -1.0, (k & 2) ? 1.0 : -1.0, (k & 4) ? 1.0 : -1.0};
}

}  // namespace

void MapParams::validate() const {
  params::checkFields(*this);
  if (!(occupied_threshold_log_odds > log_odds_min && occupied_threshold_log_odds < log_odds_max))
    throw ParamError("occupied_threshold_log_odds",
                     "expected a number between log_odds_min (" + params::formatNumber(log_odds_min) +
                         ") and log_odds_max (" + params::formatNumber(log_odds_max) + "), got " +
                         params::formatNumber(occupied_threshold_log_odds));
}

namespace internal {

/// Projective classification of a node.
enum class NodeClass {
  kSkip,   ///< nothing in it can change (out of view, behind the surfaces, or unobserved)
  kFree,   ///< every point lies in front of what all pixels that can see it measured
  kMixed,  ///< its children decide
};

/// A node's classification with the depth bounds over the pixels that can see it (a superset of
/// those of each child, so a child's test can start from them).
struct Classification {
  NodeClass node = NodeClass::kSkip;
  DepthBounds depth{0.0f, 0.0f, std::numeric_limits<float>::infinity()};  ///< unknown: decides nothing
  bool partial = true;  ///< part of the node may lie outside the image
  /// The same bounds with another class.
  Classification withNode(NodeClass n) const { return {n, depth, partial}; }
};

/// What the free pass starts from: no bounds known.
const Classification kUnknownParent{NodeClass::kMixed, {0.0f, 0.0f, std::numeric_limits<float>::infinity()}, true};

/// A hashed block: a dense tree of height block_height, leaves and summaries in Morton order.
struct Block {
  Eigen::Vector3i index = Eigen::Vector3i::Zero();  ///< block coordinates
  int z_cut = 0;  ///< leaves whose local z index is >= z_cut have their centre at or above the ground cut
  std::vector<std::int16_t> log_odds;  ///< leaves, quantized (kLogOddsScale)
  std::vector<std::uint8_t> flags;     ///< summaries of the nodes of heights 1 .. block_height
  std::vector<std::uint64_t> hits;     ///< one bit per leaf: a return fell in it in the current image
  bool hit_pending = false;            ///< some bit of `hits` is set
};

/// Summary counts of a node above the block level: how many of its blocks have each root flag.
struct VirtualCounts {
  int occupied = 0;
  int obstacle = 0;
  int saturated = 0;
};

}  // namespace internal

using internal::Block;
using internal::Classification;
using internal::kUnknownParent;
using internal::NodeClass;
using internal::VirtualCounts;

struct OccupancyMap::Impl {
  using BlockMap = std::unordered_map<std::uint64_t, Block, KeyHash>;
  using VirtualMap = std::unordered_map<std::uint64_t, VirtualCounts, KeyHash>;

  // Layout and quantized sensor model.
  int bh = 0;                    ///< block height
  int query_height = 0;          ///< query_max_height
  int top_height = 0;            ///< max(bh, query_height)
  int edge_leaves = 0;           ///< 2^bh
  std::size_t leaf_count = 0;    ///< 8^bh
  std::vector<std::size_t> level_offset;  ///< offset of height l's summaries in Block::flags (l >= 1)
  double res = 0.0;
  double block_edge = 0.0;
  std::int64_t ground_cut_leaf_z = 0;  ///< leaves with global z index >= this are above the ground cut
  std::int16_t hit_q = 0, miss_q = 0, min_q = 0, max_q = 0, occ_q = 0;
  double margin = 0.0;
  double max_range = 0.0;
  double query_radius = 0.0;
  double flat_radius = 0.0;
  std::vector<double> radius_for_height;  ///< R(h), h = 0 .. top_height

  BlockMap blocks;
  /// Direct-mapped cache of recently written blocks in front of `blocks` (integrate only; the
  /// pointers stay valid until clear(), which resets it, and a copy starts with it empty).
  struct CachedBlock {
    std::uint64_t key = ~std::uint64_t{0};
    Block* block = nullptr;
  };
  std::array<CachedBlock, 256> block_cache{};
  std::vector<VirtualMap> virtual_levels;  ///< heights bh + 1 .. query_height

  // Per-image state of integrate (scratch, memory reused).
  struct Frame {
    Eigen::Matrix3d R_CM;
    Eigen::Vector3d p_CM;
    double fx = 0, fy = 0, cx = 0, cy = 0;
    int width = 0, height = 0;
    float d_top = 0.0f;
    std::vector<std::array<Eigen::Vector3d, 8>> child_offset_C;  ///< per height: children's centres from the parent's
    std::vector<Eigen::Vector3d> half_extent_C;  ///< per height: half extents of a node's bounding box in C
    std::array<Eigen::Vector3d, 4> side_normals_C;  ///< inward normals of the planes through the outer pixel centres
  };
  Frame frame;
  std::vector<float> depth;
  DepthPyramid pyramid;
  std::vector<Block*> touched;
  std::vector<std::uint32_t> dirty, dirty_next;
  std::array<std::uint32_t, 64> spread_{};  ///< spreadBits3 of every local coordinate (block_height <= 6)
  /// An exclusion box in leaf units and the pixel rectangle its image lies in.
  struct ExclusionRect {
    int u0, u1, v0, v1;
    Eigen::Vector3d lo, hi;
  };
  std::vector<ExclusionRect> boxes;
  std::vector<const ExclusionRect*> active_boxes;

  explicit Impl(const MapParams& p) {
    bh = p.block_height;
    query_height = p.query_max_height;
    top_height = std::max(bh, query_height);
    edge_leaves = 1 << bh;
    leaf_count = std::size_t{1} << (3 * bh);
    level_offset.assign(static_cast<std::size_t>(bh) + 1, 0);
    std::size_t offset = 0;
    for (int l = 1; l <= bh; ++l) {
      level_offset[static_cast<std::size_t>(l)] = offset;
      offset += std::size_t{1} << (3 * (bh - l));
    }
    res = p.resolution_m;
    block_edge = res * edge_leaves;
    ground_cut_leaf_z =
        static_cast<std::int64_t>(std::ceil((p.ground_height_m + p.ground_clearance_m) / res - 0.5));
    hit_q = quantize(p.log_odds_hit);
    miss_q = std::min<std::int16_t>(quantize(p.log_odds_miss), -1);
    min_q = quantize(p.log_odds_min);
    max_q = quantize(p.log_odds_max);
    occ_q = quantize(p.occupied_threshold_log_odds);
    margin = p.surface_margin_m;
    max_range = p.max_range_m;
    query_radius = p.query_radius_m;
    flat_radius = p.flat_query_radius_m;
    for (int h = 0; h <= top_height; ++h)
      radius_for_height.push_back(std::pow(p.coarsen_base, h / p.coarsen_levels) - p.coarsen_offset_m);
    virtual_levels.resize(static_cast<std::size_t>(std::max(0, query_height - bh)));
    for (std::uint32_t i = 0; i < spread_.size(); ++i) spread_[i] = internal::spreadBits3(i);
  }

  double cellSize(int h) const { return res * std::ldexp(1.0, h); }

  // ---- Blocks and summaries -------------------------------------------------------------------

  const Block* findBlock(std::int64_t x, std::int64_t y, std::int64_t z) const {
    const auto it = blocks.find(packKey(x, y, z));
    return it == blocks.end() ? nullptr : &it->second;
  }

  /// The block at (x, y, z) for writing, nullptr if it does not exist; through the cache.
  Block* writableBlock(std::int64_t x, std::int64_t y, std::int64_t z) {
    const std::uint64_t key = packKey(x, y, z);
    CachedBlock& c = block_cache[KeyHash{}(key) & (block_cache.size() - 1)];
    if (c.key == key) return c.block;
    const auto it = blocks.find(key);
    if (it == blocks.end()) return nullptr;
    c = {key, &it->second};
    return c.block;
  }

  void resetCache() { block_cache.fill(CachedBlock{}); }

  Block& createBlock(const Eigen::Vector3i& index) {
    const std::uint64_t key = packKey(index.x(), index.y(), index.z());
    Block& b = blocks[key];
    block_cache[KeyHash{}(key) & (block_cache.size() - 1)] = {key, &b};
    b.index = index;
    const std::int64_t cut = ground_cut_leaf_z - static_cast<std::int64_t>(index.z()) * edge_leaves;
    b.z_cut = static_cast<int>(std::clamp<std::int64_t>(cut, 0, edge_leaves));
    b.log_odds.assign(leaf_count, 0);
    b.flags.assign(level_offset[static_cast<std::size_t>(bh)] + 1, 0);
    b.hits.assign((leaf_count + 63) / 64, 0);
    return b;
  }

  std::uint8_t leafFlags(const Block& b, std::uint32_t j) const {
    const std::int16_t v = b.log_odds[j];
    std::uint8_t f = 0;
    if (v > occ_q) f |= static_cast<std::uint8_t>(static_cast<int>(compactBits3(j >> 2)) >= b.z_cut ? kOccupied | kObstacle
                                                                                                       : kOccupied);
    if (v <= min_q) f |= kSaturated;
    return f;
  }

  std::uint8_t nodeFlags(const Block& b, int l, std::uint32_t j) const {
    return l == 0 ? leafFlags(b, j) : b.flags[level_offset[static_cast<std::size_t>(l)] + j];
  }

  std::uint8_t rootFlags(const Block& b) const { return b.flags[level_offset[static_cast<std::size_t>(bh)]]; }

  /// Recomputes the summary of node j of height l >= 1 from its eight children.
  void recomputeNode(Block& b, int l, std::uint32_t j) {
    std::uint8_t any = 0, all = kSaturated;
    if (l == 1) {
      const int z0 = 2 * static_cast<int>(compactBits3(j >> 2));
      const std::int16_t* v = &b.log_odds[8 * static_cast<std::size_t>(j)];
      for (int k = 0; k < 8; ++k) {
        if (v[k] > occ_q) any |= (z0 + (k >> 2) >= b.z_cut) ? kOccupied | kObstacle : kOccupied;
        if (v[k] > min_q) all = 0;
      }
    } else {
      const std::uint8_t* c = &b.flags[level_offset[static_cast<std::size_t>(l - 1)] + 8 * static_cast<std::size_t>(j)];
      for (int k = 0; k < 8; ++k) {
        any |= c[k];
        all &= c[k];
      }
    }
    b.flags[level_offset[static_cast<std::size_t>(l)] + j] =
        static_cast<std::uint8_t>((any & (kOccupied | kObstacle)) | (all & kSaturated));
  }

  /// Adds the miss to every leaf of node j of height l and recomputes the summaries below it.
  void applyFree(Block& b, int l, std::uint32_t j) {
    const std::size_t first = static_cast<std::size_t>(j) << (3 * l), count = std::size_t{1} << (3 * l);
    std::int16_t* v = &b.log_odds[first];
    const int lo = min_q, miss = miss_q;
    for (std::size_t i = 0; i < count; ++i) v[i] = static_cast<std::int16_t>(std::max(v[i] + miss, lo));
    for (int m = 1; m <= l; ++m) {
      const std::uint32_t n0 = j << (3 * (l - m)), n1 = (j + 1) << (3 * (l - m));
      for (std::uint32_t n = n0; n < n1; ++n) recomputeNode(b, m, n);
    }
  }

  /// Keeps the counts of the levels above the blocks in step with a change of b's root summary.
  void rootChanged(const Block& b, std::uint8_t before) {
    const std::uint8_t after = rootFlags(b);
    if (after == before) return;
    const auto delta = [&](std::uint8_t bit) { return ((after & bit) ? 1 : 0) - ((before & bit) ? 1 : 0); };
    const int d_occ = delta(kOccupied), d_obs = delta(kObstacle), d_sat = delta(kSaturated);
    for (int h = bh + 1; h <= query_height; ++h) {
      VirtualMap& level = virtual_levels[static_cast<std::size_t>(h - bh - 1)];
      const int s = h - bh;
      const std::uint64_t key =
          packKey(floorShift(b.index.x(), s), floorShift(b.index.y(), s), floorShift(b.index.z(), s));
      VirtualCounts& c = level[key];
      c.occupied += d_occ;
      c.obstacle += d_obs;
      c.saturated += d_sat;
      if (c.occupied == 0 && c.obstacle == 0 && c.saturated == 0) level.erase(key);
    }
  }

  // ---- Integration ----------------------------------------------------------------------------

  void integrate(const DepthImage& image, const CameraInfo& camera, const Pose3& X_MC,
                 const std::vector<Box3>& exclusions);
  void maskAndMarkHits(const DepthImage& image, const CameraInfo& camera, const Pose3& X_MC,
                       const std::vector<Box3>& exclusions);
  void freePass(const Pose3& X_MC);
  void freeVirtual(int l, const Eigen::Vector3i& index, const Eigen::Vector3d& q, const Classification& parent);
  bool freeDescend(Block*& b, const Eigen::Vector3i& block_index, int l, std::uint32_t j, const Eigen::Vector3d& q,
                   const Classification& parent);
  Classification classify(const Eigen::Vector3d& q, int l, const Classification& parent) const;
  void applyHits();

  // ---- Queries --------------------------------------------------------------------------------

  template <class Fn>
  void forEachBlockNear(const Eigen::Vector3d& p, double radius, Fn&& fn) const;
  void queryVirtual(const Eigen::Vector3d& p, int l, const Eigen::Vector3i& index, std::vector<ObstacleCell>& out) const;
  void queryBlock(const Eigen::Vector3d& p, const Block& b, int l, std::uint32_t j, const Eigen::Vector3d& c,
                  std::vector<ObstacleCell>& out) const;
  void queryFlat(const Eigen::Vector3d& p, const Block& b, int l, std::uint32_t j, const Eigen::Vector3d& c,
                 std::vector<ObstacleCell>& out) const;
  Eigen::Vector3d blockCentre(const Block& b) const { return (b.index.cast<double>().array() + 0.5) * block_edge; }
};

// ---- Integration ------------------------------------------------------------------------------

void OccupancyMap::Impl::integrate(const DepthImage& image, const CameraInfo& camera, const Pose3& X_MC,
                                   const std::vector<Box3>& exclusions) {
  const CameraIntrinsics& in = camera.intrinsics;
  if (image.width != in.width || image.height != in.height)
    throw std::invalid_argument("OccupancyMap::integrate: depth image of " + std::to_string(image.width) + " x " +
                                std::to_string(image.height) + " pixels, camera '" + camera.name + "' has " +
                                std::to_string(in.width) + " x " + std::to_string(in.height));
  if (image.depth_m.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height))
    throw std::invalid_argument("OccupancyMap::integrate: depth image of " + std::to_string(image.width) + " x " +
                                std::to_string(image.height) + " pixels holds " +
                                std::to_string(image.depth_m.size()) + " values");
  if (!X_MC.R.allFinite() || !X_MC.p.allFinite())
    throw std::invalid_argument("OccupancyMap::integrate: the camera pose X_MC is not finite");
  maskAndMarkHits(image, camera, X_MC, exclusions);
  pyramid.build(depth.data(), image.width, image.height);
  freePass(X_MC);
  applyHits();
}

void OccupancyMap::Impl::maskAndMarkHits(const DepthImage& image, const CameraInfo& camera, const Pose3& X_MC,
                                         const std::vector<Box3>& exclusions) {
  const CameraIntrinsics& in = camera.intrinsics;
  const int w = image.width, h = image.height;
  const float z_lo = static_cast<float>(std::max(camera.min_range_m, kMinProjectableZ));
  const double camera_max = camera.max_range_m > 0.0 ? camera.max_range_m : max_range;
  const float z_hi = static_cast<float>(std::min(max_range, camera_max));
  depth.resize(image.depth_m.size());
  const double inv_res = 1.0 / res;

  // The exclusion boxes in leaf units, each with the pixels its image can cover.
  boxes.clear();
  const Pose3 X_CM = X_MC.inverse();
  for (const Box3& box : exclusions) {
    double u_lo = std::numeric_limits<double>::infinity(), u_hi = -u_lo, v_lo = u_lo, v_hi = -u_lo;
    int in_front = 0;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d corner((k & 1) ? box.max_M.x() : box.min_M.x(), (k & 2) ? box.max_M.y() : box.min_M.y(),
                                   (k & 4) ? box.max_M.z() : box.min_M.z());
      const Eigen::Vector3d c = X_CM * corner;
      if (c.z() <= kMinProjectableZ) continue;
      ++in_front;
      u_lo = std::min(u_lo, in.cx + in.fx * c.x() / c.z());
      u_hi = std::max(u_hi, in.cx + in.fx * c.x() / c.z());
      v_lo = std::min(v_lo, in.cy + in.fy * c.y() / c.z());
      v_hi = std::max(v_hi, in.cy + in.fy * c.y() / c.z());
    }
    if (in_front == 0) continue;  // wholly behind the camera
    ExclusionRect r{0, w - 1, 0, h - 1, box.min_M * inv_res, box.max_M * inv_res};
    if (in_front == 8) {  // the hull of the projected corners bounds the box's image
      r.u0 = static_cast<int>(std::max(0.0, std::ceil(u_lo)));
      r.u1 = static_cast<int>(std::min<double>(w - 1, std::floor(u_hi)));
      r.v0 = static_cast<int>(std::max(0.0, std::ceil(v_lo)));
      r.v1 = static_cast<int>(std::min<double>(h - 1, std::floor(v_hi)));
    }
    if (r.u0 <= r.u1 && r.v0 <= r.v1) boxes.push_back(r);
  }

  // One pass: range check, removal of points inside a box, and the returns: one bit per leaf and
  // image, applied after the free pass so a return always wins. In leaf units p / res = o + d *
  // ray(u, v) with ray = R (x_u, y_v, 1) / res.
  const double limit = static_cast<double>(kKeyHalfRange - 1) * edge_leaves;  // < kFastRoundRange
  static_assert(kKeyHalfRange * 64 < static_cast<std::int64_t>(kFastRoundRange), "leaf indices exceed fastFloor");
  const Eigen::Vector3d o = X_MC.p * inv_res;
  const Eigen::Vector3d ax = X_MC.R.col(0) * (inv_res / in.fx), ay = X_MC.R.col(1) * (inv_res / in.fy);
  const Eigen::Vector3d az = X_MC.R.col(2) * inv_res - ax * in.cx - ay * in.cy;
  Block* last = nullptr;
  Eigen::Matrix<std::int64_t, 3, 1> last_block(std::numeric_limits<std::int64_t>::min(), 0, 0);
  Eigen::Matrix<std::int64_t, 3, 1> last_leaf(std::numeric_limits<std::int64_t>::min(), 0, 0);
  const std::int64_t mask = edge_leaves - 1;
  for (int v = 0; v < h; ++v) {
    const std::size_t row_start = static_cast<std::size_t>(v) * static_cast<std::size_t>(w);
    const float* in_row = &image.depth_m[row_start];
    float* row = &depth[row_start];
    active_boxes.clear();
    for (const ExclusionRect& r : boxes)
      if (v >= r.v0 && v <= r.v1) active_boxes.push_back(&r);
    const Eigen::Vector3d row_ray = az + ay * v;
    for (int u = 0; u < w; ++u) {
      const float d = in_row[u];
      row[u] = 0.0f;
      if (!(d >= z_lo && d <= z_hi)) continue;  // also NaN
      const Eigen::Vector3d p = o + (row_ray + ax * u) * static_cast<double>(d);
      bool excluded = false;
      for (const ExclusionRect* r : active_boxes)
        excluded |= u >= r->u0 && u <= r->u1 && (p.array() >= r->lo.array()).all() && (p.array() <= r->hi.array()).all();
      if (excluded) continue;
      row[u] = d;
      if (!(std::abs(p.x()) < limit && std::abs(p.y()) < limit && std::abs(p.z()) < limit)) continue;
      const std::int64_t lx = fastFloor(p.x()), ly = fastFloor(p.y()), lz = fastFloor(p.z());
      if (lx == last_leaf.x() && ly == last_leaf.y() && lz == last_leaf.z()) continue;  // its bit is set
      last_leaf = {lx, ly, lz};
      const Eigen::Matrix<std::int64_t, 3, 1> bi(lx >> bh, ly >> bh, lz >> bh);
      if (bi != last_block) {
        last_block = bi;
        last = writableBlock(bi.x(), bi.y(), bi.z());
        if (!last) last = &createBlock(bi.cast<int>());
      }
      const std::uint32_t m = spread_[static_cast<std::size_t>(lx & mask)] |
                              (spread_[static_cast<std::size_t>(ly & mask)] << 1) |
                              (spread_[static_cast<std::size_t>(lz & mask)] << 2);
      last->hits[m >> 6] |= std::uint64_t{1} << (m & 63);
      if (!last->hit_pending) {
        last->hit_pending = true;
        touched.push_back(last);
      }
    }
  }
}

Classification OccupancyMap::Impl::classify(const Eigen::Vector3d& q, int l, const Classification& parent) const {
  const Frame& f = frame;
  const Eigen::Vector3d& r = f.half_extent_C[static_cast<std::size_t>(l)];
  const double z_near = q.z() - r.z(), z_far = q.z() + r.z();
  if (z_far <= kMinProjectableZ || z_near + margin >= f.d_top) return {};
  if (z_near <= kMinProjectableZ) {
    // Across the optical centre's plane: outside the field of view if beyond one of its side planes;
    // a leaf can never be freed (part of it is behind the camera).
    for (const Eigen::Vector3d& n : f.side_normals_C)
      if (n.dot(q) + n.cwiseAbs().dot(r) < 0.0) return {};
    return kUnknownParent.withNode(l == 0 ? NodeClass::kSkip : NodeClass::kMixed);
  }
  // A node is free if every pixel that can see it measured a depth beyond it; a leaf also if some of
  // them have no depth (no return, out of range, a person removed) while the others, at least one,
  // see beyond it, as a ray caster frees every cell a return's ray crosses. The parent's pixels are
  // a superset of this node's, so its bounds may already decide (all valid, all beyond; or all in
  // front of the node).
  const float free_beyond = static_cast<float>(z_far + margin);
  if (parent.depth.max <= z_near + margin) return {};
  if (!parent.partial && parent.depth.min > free_beyond) return parent.withNode(NodeClass::kFree);
  // Pixel centres whose rays can pass through the node's bounding box in C (x / z and y / z bounds).
  const double inv_near = 1.0 / z_near, inv_far = 1.0 / z_far;
  const double x_lo = (q.x() - r.x()) * (q.x() - r.x() < 0 ? inv_near : inv_far);
  const double x_hi = (q.x() + r.x()) * (q.x() + r.x() > 0 ? inv_near : inv_far);
  const double y_lo = (q.y() - r.y()) * (q.y() - r.y() < 0 ? inv_near : inv_far);
  const double y_hi = (q.y() + r.y()) * (q.y() + r.y() > 0 ? inv_near : inv_far);
  const double w = f.width, h = f.height;
  const int u0 = static_cast<int>(fastCeil(std::clamp(f.cx + f.fx * x_lo, -2.0, w + 1)));
  const int u1 = static_cast<int>(fastFloor(std::clamp(f.cx + f.fx * x_hi, -2.0, w + 1)));
  const int v0 = static_cast<int>(fastCeil(std::clamp(f.cy + f.fy * y_lo, -2.0, h + 1)));
  const int v1 = static_cast<int>(fastFloor(std::clamp(f.cy + f.fy * y_hi, -2.0, h + 1)));
  const int cu0 = std::max(u0, 0), cu1 = std::min(u1, f.width - 1);
  const int cv0 = std::max(v0, 0), cv1 = std::min(v1, f.height - 1);
  if (cu0 > cu1 || cv0 > cv1) return {};  // no pixel sees it
  Classification c;
  c.partial = cu0 != u0 || cu1 != u1 || cv0 != v0 || cv1 != v1;
  // A node that may reach out of the image cannot be freed whole; below kMinPartialHeight it is left
  // alone rather than split further (the next images see that sliver from inside their view).
  if (c.partial && l < kMinPartialHeight) return {};
  if (l == 0) {  // a leaf is free or stays as it is: only the free test matters (some pixel must be valid)
    const float m = pyramid.queryMinValid(cu0, cu1, cv0, cv1);
    c.node = m > free_beyond && m < std::numeric_limits<float>::infinity() ? NodeClass::kFree : NodeClass::kSkip;
    return c;
  }
  c.depth = pyramid.query(cu0, cu1, cv0, cv1);
  if (c.depth.max <= z_near + margin) c.node = NodeClass::kSkip;
  else if (!c.partial && c.depth.min > free_beyond) c.node = NodeClass::kFree;
  else c.node = NodeClass::kMixed;
  return c;
}

bool OccupancyMap::Impl::freeDescend(Block*& b, const Eigen::Vector3i& block_index, int l, std::uint32_t j,
                                     const Eigen::Vector3d& q, const Classification& parent) {
  // Only misses happen here, and they cannot change a saturated leaf.
  if (b && (nodeFlags(*b, l, j) & kSaturated)) return false;
  const Classification c = classify(q, l, parent);
  if (c.node == NodeClass::kSkip) return false;
  if (c.node == NodeClass::kFree) {
    if (!b) b = &createBlock(block_index);
    if (l == 0) {
      b->log_odds[j] = static_cast<std::int16_t>(std::max<int>(b->log_odds[j] + miss_q, min_q));
    } else {
      applyFree(*b, l, j);
    }
    return true;
  }
  if (l == 0) return false;
  bool changed = false;
  const auto& offsets = frame.child_offset_C[static_cast<std::size_t>(l)];
  for (std::uint32_t k = 0; k < 8; ++k) changed |= freeDescend(b, block_index, l - 1, 8 * j + k, q + offsets[k], c);
  if (changed) recomputeNode(*b, l, j);
  return changed;
}

void OccupancyMap::Impl::freeVirtual(int l, const Eigen::Vector3i& index, const Eigen::Vector3d& q,
                                     const Classification& parent) {
  if (l == bh) {
    const Eigen::Matrix<std::int64_t, 3, 1> i64 = index.cast<std::int64_t>();
    if (!inKeyRange(i64)) return;
    Block* b = writableBlock(i64.x(), i64.y(), i64.z());
    const std::uint8_t before = b ? rootFlags(*b) : 0;
    if (freeDescend(b, index, bh, 0, q, parent)) rootChanged(*b, before);
    return;
  }
  Classification c = classify(q, l, parent);
  if (c.node == NodeClass::kSkip) return;
  // Above the blocks every block is visited (a free cell here would have to create all of them).
  const auto& offsets = frame.child_offset_C[static_cast<std::size_t>(l)];
  for (int k = 0; k < 8; ++k)
    freeVirtual(l - 1, 2 * index + Eigen::Vector3i(k & 1, (k >> 1) & 1, k >> 2), q + offsets[static_cast<std::size_t>(k)],
                c);
}

void OccupancyMap::Impl::freePass(const Pose3& X_MC) {
  Frame& f = frame;
  f.d_top = pyramid.maxDepth();
  if (f.d_top <= 0.0f) return;
  f.R_CM = X_MC.R.transpose();
  f.p_CM = -(f.R_CM * X_MC.p);
  // The bounding box of the viewing frustum up to the deepest return, covered by cells of a height
  // `start` at least kFreePassStartEdgeM wide and at most kFreePassStartCells per axis.
  const Eigen::Vector3d& o = X_MC.p;
  Eigen::Vector3d lo = o, hi = o;
  for (const double u : {-0.5, f.width - 0.5})
    for (const double v : {-0.5, f.height - 0.5}) {
      const double d = f.d_top;
      const Eigen::Vector3d c = X_MC * Eigen::Vector3d((u - f.cx) / f.fx * d, (v - f.cy) / f.fy * d, d);
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
    }
  const double extent = (hi - lo).maxCoeff();
  int start = bh;
  while (start < bh + kMaxFreePassLevels &&
         (cellSize(start) < kFreePassStartEdgeM || extent > kFreePassStartCells * cellSize(start)))
    ++start;
  f.child_offset_C.resize(static_cast<std::size_t>(start) + 1);
  f.half_extent_C.resize(static_cast<std::size_t>(start) + 1);
  f.side_normals_C = {Eigen::Vector3d(1, 0, f.cx / f.fx), Eigen::Vector3d(-1, 0, (f.width - 1 - f.cx) / f.fx),
                      Eigen::Vector3d(0, 1, f.cy / f.fy), Eigen::Vector3d(0, -1, (f.height - 1 - f.cy) / f.fy)};
  const Eigen::Vector3d abs_row_sums = f.R_CM.cwiseAbs().rowwise().sum();
  for (int l = 0; l <= start; ++l) {
    const double e = cellSize(l);
    f.half_extent_C[static_cast<std::size_t>(l)] = 0.5 * e * abs_row_sums;
    for (int k = 0; k < 8; ++k)
      f.child_offset_C[static_cast<std::size_t>(l)][static_cast<std::size_t>(k)] = f.R_CM * (childSign(k) * (0.25 * e));
  }
  const double e = cellSize(start);
  const double limit = static_cast<double>(kKeyHalfRange >> (start - bh)) - 1;
  Eigen::Vector3i i_lo, i_hi;
  for (int a = 0; a < 3; ++a) {
    i_lo[a] = static_cast<int>(std::clamp(std::floor(lo[a] / e), -limit, limit));
    i_hi[a] = static_cast<int>(std::clamp(std::floor(hi[a] / e), -limit, limit));
  }
  for (int z = i_lo.z(); z <= i_hi.z(); ++z)
    for (int y = i_lo.y(); y <= i_hi.y(); ++y)
      for (int x = i_lo.x(); x <= i_hi.x(); ++x) {
        const Eigen::Vector3d c_M = (Eigen::Vector3d(x, y, z).array() + 0.5) * e;
        freeVirtual(start, {x, y, z}, f.R_CM * c_M + f.p_CM, kUnknownParent);
      }
}

void OccupancyMap::Impl::applyHits() {
  for (Block* b : touched) {
    const std::uint8_t before = rootFlags(*b);
    dirty.clear();
    for (std::size_t wi = 0; wi < b->hits.size(); ++wi) {
      std::uint64_t bits = b->hits[wi];
      b->hits[wi] = 0;
      while (bits) {
        const std::uint32_t m = static_cast<std::uint32_t>(wi * 64 + static_cast<std::size_t>(__builtin_ctzll(bits)));
        bits &= bits - 1;
        b->log_odds[m] = static_cast<std::int16_t>(std::min<int>(b->log_odds[m] + hit_q, max_q));
        if (dirty.empty() || dirty.back() != m >> 3) dirty.push_back(m >> 3);
      }
    }
    b->hit_pending = false;
    for (int l = 1; l <= bh; ++l) {
      dirty_next.clear();
      for (const std::uint32_t j : dirty) {
        recomputeNode(*b, l, j);
        if (dirty_next.empty() || dirty_next.back() != j >> 3) dirty_next.push_back(j >> 3);
      }
      std::swap(dirty, dirty_next);
    }
    rootChanged(*b, before);
  }
  touched.clear();
}

// ---- Queries ----------------------------------------------------------------------------------

template <class Fn>
void OccupancyMap::Impl::forEachBlockNear(const Eigen::Vector3d& p, double radius, Fn&& fn) const {
  const double limit = static_cast<double>(kKeyHalfRange - 1);
  Eigen::Vector3d lo, hi;
  double range_count = 1.0;
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::clamp(std::floor((p[a] - radius) / block_edge), -limit, limit);
    hi[a] = std::clamp(std::floor((p[a] + radius) / block_edge), -limit, limit);
    range_count *= hi[a] - lo[a] + 1;
  }
  const double half = 0.5 * block_edge;
  if (range_count < static_cast<double>(blocks.size())) {
    for (std::int64_t z = static_cast<std::int64_t>(lo.z()); z <= static_cast<std::int64_t>(hi.z()); ++z)
      for (std::int64_t y = static_cast<std::int64_t>(lo.y()); y <= static_cast<std::int64_t>(hi.y()); ++y)
        for (std::int64_t x = static_cast<std::int64_t>(lo.x()); x <= static_cast<std::int64_t>(hi.x()); ++x)
          if (const Block* b = findBlock(x, y, z); b && nearestDistance(p, blockCentre(*b), half) <= radius) fn(*b);
  } else {
    for (const auto& entry : blocks)
      if (nearestDistance(p, blockCentre(entry.second), half) <= radius) fn(entry.second);
  }
}

void OccupancyMap::Impl::queryBlock(const Eigen::Vector3d& p, const Block& b, int l, std::uint32_t j,
                                    const Eigen::Vector3d& c, std::vector<ObstacleCell>& out) const {
  if (!(nodeFlags(b, l, j) & kObstacle)) return;
  const double e = cellSize(l);
  if (nearestDistance(p, c, 0.5 * e) > query_radius) return;
  if (l == 0 || (l <= query_height && (c - p).norm() > radius_for_height[static_cast<std::size_t>(l)])) {
    out.push_back({c, e});
    return;
  }
  for (int k = 0; k < 8; ++k)
    queryBlock(p, b, l - 1, 8 * j + static_cast<std::uint32_t>(k), c + childSign(k) * (0.25 * e), out);
}

void OccupancyMap::Impl::queryVirtual(const Eigen::Vector3d& p, int l, const Eigen::Vector3i& index,
                                      std::vector<ObstacleCell>& out) const {
  const double e = cellSize(l);
  const Eigen::Vector3d c = (index.cast<double>().array() + 0.5) * e;
  if (nearestDistance(p, c, 0.5 * e) > query_radius) return;
  if ((c - p).norm() > radius_for_height[static_cast<std::size_t>(l)]) {
    out.push_back({c, e});
    return;
  }
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3i child = 2 * index + Eigen::Vector3i(k & 1, (k >> 1) & 1, k >> 2);
    if (l - 1 > bh) {
      const VirtualMap& level = virtual_levels[static_cast<std::size_t>(l - 1 - bh - 1)];
      const auto it = level.find(packKey(child.x(), child.y(), child.z()));
      if (it != level.end() && it->second.obstacle > 0) queryVirtual(p, l - 1, child, out);
    } else if (const Block* b = findBlock(child.x(), child.y(), child.z())) {
      queryBlock(p, *b, bh, 0, blockCentre(*b), out);
    }
  }
}

void OccupancyMap::Impl::queryFlat(const Eigen::Vector3d& p, const Block& b, int l, std::uint32_t j,
                                   const Eigen::Vector3d& c, std::vector<ObstacleCell>& out) const {
  if (!(nodeFlags(b, l, j) & kObstacle)) return;
  const double e = cellSize(l);
  if (nearestDistance(p, c, 0.5 * e) > flat_radius) return;  // no leaf centre of it can be within
  if (l == 0) {
    if ((c - p).norm() < flat_radius) out.push_back({c, e});
    return;
  }
  for (int k = 0; k < 8; ++k)
    queryFlat(p, b, l - 1, 8 * j + static_cast<std::uint32_t>(k), c + childSign(k) * (0.25 * e), out);
}

// ---- OccupancyMap -----------------------------------------------------------------------------

OccupancyMap::OccupancyMap(const MapParams& params) : params_((params.validate(), params)) {
  impl_ = std::make_unique<Impl>(params_);
  occupied_threshold_ = impl_->occ_q / kLogOddsScale;
}

OccupancyMap::~OccupancyMap() = default;
OccupancyMap::OccupancyMap(const OccupancyMap& other)
    : params_(other.params_), occupied_threshold_(other.occupied_threshold_),
      impl_(std::make_unique<Impl>(*other.impl_)) {
  impl_->resetCache();
}
OccupancyMap& OccupancyMap::operator=(const OccupancyMap& other) {
  if (this != &other) *this = OccupancyMap(other);
  return *this;
}
OccupancyMap::OccupancyMap(OccupancyMap&&) noexcept = default;
OccupancyMap& OccupancyMap::operator=(OccupancyMap&&) noexcept = default;

void OccupancyMap::integrate(const DepthImage& image, const CameraInfo& camera, const Pose3& X_MC,
                             const std::vector<Box3>& exclusions) {
  Impl& m = *impl_;
  const CameraIntrinsics& in = camera.intrinsics;
  in.validate();
  m.frame.fx = in.fx;
  m.frame.fy = in.fy;
  m.frame.cx = in.cx;
  m.frame.cy = in.cy;
  m.frame.width = in.width;
  m.frame.height = in.height;
  m.integrate(image, camera, X_MC, exclusions);
}

void OccupancyMap::obstacleCells(const Eigen::Vector3d& p_M, std::vector<ObstacleCell>& out) const {
  const Impl& m = *impl_;
  out.clear();
  if (m.query_height > m.bh) {
    for (const auto& [key, counts] : m.virtual_levels.back())
      if (counts.obstacle > 0) m.queryVirtual(p_M, m.query_height, unpackKey(key), out);
    return;
  }
  m.forEachBlockNear(p_M, m.query_radius,
                     [&](const Block& b) { m.queryBlock(p_M, b, m.bh, 0, m.blockCentre(b), out); });
}

std::vector<ObstacleCell> OccupancyMap::obstacleCells(const Eigen::Vector3d& p_M) const {
  std::vector<ObstacleCell> out;
  obstacleCells(p_M, out);
  return out;
}

void OccupancyMap::flatObstacleCells(const Eigen::Vector3d& p_M, std::vector<ObstacleCell>& out) const {
  const Impl& m = *impl_;
  out.clear();
  m.forEachBlockNear(p_M, m.flat_radius,
                     [&](const Block& b) { m.queryFlat(p_M, b, m.bh, 0, m.blockCentre(b), out); });
}

std::vector<ObstacleCell> OccupancyMap::flatObstacleCells(const Eigen::Vector3d& p_M) const {
  std::vector<ObstacleCell> out;
  flatObstacleCells(p_M, out);
  return out;
}

Eigen::Vector3i OccupancyMap::leafIndex(const Eigen::Vector3d& p_M) const {
  if (!p_M.allFinite()) return Eigen::Vector3i::Zero();
  const Eigen::Vector3d i = (p_M / impl_->res).array().floor();
  const double limit = static_cast<double>(std::numeric_limits<int>::max());
  return i.cwiseMax(-limit).cwiseMin(limit).cast<int>();
}

double OccupancyMap::leafLogOdds(const Eigen::Vector3i& index) const {
  const Impl& m = *impl_;
  const std::int64_t bx = floorShift(index.x(), m.bh), by = floorShift(index.y(), m.bh), bz = floorShift(index.z(), m.bh);
  if (!inKeyRange({bx, by, bz})) return 0.0;
  const Block* b = m.findBlock(bx, by, bz);
  if (!b) return 0.0;
  const std::uint32_t mask = static_cast<std::uint32_t>(m.edge_leaves - 1);
  const std::uint32_t j = mortonEncode(static_cast<std::uint32_t>(index.x()) & mask,
                                       static_cast<std::uint32_t>(index.y()) & mask,
                                       static_cast<std::uint32_t>(index.z()) & mask);
  return b->log_odds[j] / kLogOddsScale;
}

double OccupancyMap::logOdds(const Eigen::Vector3d& p_M) const {
  if (!p_M.allFinite()) return 0.0;
  return leafLogOdds(leafIndex(p_M));
}

NodeSummary OccupancyMap::summary(int height, const Eigen::Vector3i& index) const {
  const Impl& m = *impl_;
  if (height < 0 || height > m.top_height)
    throw std::out_of_range("OccupancyMap::summary: height " + std::to_string(height) + " outside [0, " +
                            std::to_string(m.top_height) + "]");
  const auto fromFlags = [](std::uint8_t f) {
    return NodeSummary{(f & kOccupied) != 0, (f & kObstacle) != 0, (f & kSaturated) != 0};
  };
  if (height > m.bh) {
    const Impl::VirtualMap& level = m.virtual_levels[static_cast<std::size_t>(height - m.bh - 1)];
    const auto it = level.find(packKey(index.x(), index.y(), index.z()));
    if (it == level.end()) return {};
    const int blocks_below = 1 << (3 * (height - m.bh));
    return {it->second.occupied > 0, it->second.obstacle > 0, it->second.saturated == blocks_below};
  }
  const int s = m.bh - height;
  const std::int64_t bx = floorShift(index.x(), s), by = floorShift(index.y(), s), bz = floorShift(index.z(), s);
  if (!inKeyRange({bx, by, bz})) return {};
  const Block* b = m.findBlock(bx, by, bz);
  if (!b) return {};
  const std::uint32_t mask = (std::uint32_t{1} << s) - 1;
  const std::uint32_t j = mortonEncode(static_cast<std::uint32_t>(index.x()) & mask,
                                       static_cast<std::uint32_t>(index.y()) & mask,
                                       static_cast<std::uint32_t>(index.z()) & mask);
  return fromFlags(m.nodeFlags(*b, height, j));
}

void OccupancyMap::forEachLeaf(const std::function<void(const Eigen::Vector3i&, double)>& fn) const {
  const Impl& m = *impl_;
  for (const auto& entry : m.blocks) {
    const Block& b = entry.second;
    const Eigen::Vector3i origin = b.index * m.edge_leaves;
    for (std::uint32_t j = 0; j < m.leaf_count; ++j) {
      const Eigen::Vector3i local(static_cast<int>(compactBits3(j)), static_cast<int>(compactBits3(j >> 1)),
                                  static_cast<int>(compactBits3(j >> 2)));
      fn(origin + local, b.log_odds[j] / kLogOddsScale);
    }
  }
}

double OccupancyMap::radiusForHeight(int height) const {
  return std::pow(params_.coarsen_base, height / params_.coarsen_levels) - params_.coarsen_offset_m;
}

double OccupancyMap::cellSize(int height) const { return impl_->cellSize(height); }

std::size_t OccupancyMap::blockCount() const { return impl_->blocks.size(); }

std::size_t OccupancyMap::memoryBytes() const {
  const Impl& m = *impl_;
  // A hash node: the value, the next pointer and the cached hash; plus one pointer per bucket.
  const auto tableBytes = [](const auto& table, std::size_t value_size) {
    return table.size() * (value_size + 2 * sizeof(void*)) + table.bucket_count() * sizeof(void*);
  };
  std::size_t bytes = tableBytes(m.blocks, sizeof(std::pair<const std::uint64_t, Block>));
  for (const auto& entry : m.blocks) {
    const Block& b = entry.second;
    bytes += b.log_odds.capacity() * sizeof(std::int16_t) + b.flags.capacity() + b.hits.capacity() * sizeof(std::uint64_t);
  }
  for (const auto& level : m.virtual_levels)
    bytes += tableBytes(level, sizeof(std::pair<const std::uint64_t, VirtualCounts>));
  return bytes;
}

void OccupancyMap::clear() {
  impl_->blocks.clear();
  impl_->resetCache();
  for (auto& level : impl_->virtual_levels) level.clear();
}

}  // namespace leash::mapping
