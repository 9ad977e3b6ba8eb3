#pragma once
/// @file depth_pyramid.h
/// Internal: a min / max pyramid of a depth image, so that the projective integration bounds the
/// depths the pixels of a rectangle saw with a few reads.
///
/// Level 0 is the image; cell (i, j) of level L covers pixels [i 2^L, (i+1) 2^L) x [j 2^L,
/// (j+1) 2^L) clipped to the image. Invalid pixels (depth 0) count as depth 0 in `min` (below every
/// depth a node can have, so they keep a node from being free), as +infinity in `min_valid` and as
/// 0 in `max`.

#include <vector>

namespace leash::mapping::internal {

/// Depth bounds over a set of pixels [m].
struct DepthBounds {
  float min = 0.0f;        ///< smallest depth, 0 if a pixel is invalid
  float min_valid = 0.0f;  ///< smallest depth of the valid pixels (+infinity if none)
  float max = 0.0f;        ///< largest depth (0 if no pixel is valid)
};

/// The pyramid; rebuilt per image, its memory reused.
class DepthPyramid {
 public:
  /// Rebuilds from `depth` (row-major, width * height, 0 = invalid). width, height >= 1.
  void build(const float* depth, int width, int height);
  /// Bounds over a superset of the pixels [u0, u1] x [v0, v1] (inclusive, inside the image,
  /// u0 <= u1, v0 <= v1): the cells of the finest level on which the rectangle meets at most
  /// kMaxCells x kMaxCells (exact for rectangles of up to kMaxCells pixels a side; otherwise less
  /// than a cell, under a third of the rectangle, too much on each side).
  DepthBounds query(int u0, int u1, int v0, int v1) const;
  /// Only DepthBounds::min_valid of query (what a leaf's free test needs), at a third of the reads.
  float queryMinValid(int u0, int u1, int v0, int v1) const;
  /// Largest depth of the image (0 if no pixel is valid).
  float maxDepth() const { return levels_[static_cast<std::size_t>(num_levels_ - 1)].max.front(); }

 private:
  static constexpr int kMaxCells = 4;
  struct Level {
    int width = 0;
    int height = 0;
    std::vector<float> min, min_valid, max;  ///< row-major, width * height each
  };
  /// The level a query of [u0, u1] x [v0, v1] reads.
  int levelFor(int u0, int u1, int v0, int v1) const;
  std::vector<Level> levels_;
  int num_levels_ = 0;
};

}  // namespace leash::mapping::internal
