#pragma once
/// @file depth_pyramid.h
/// Internal: a min / max pyramid of a depth image, so that the projective integration bounds the
/// depths every pixel in a rectangle saw with at most four reads.
///
/// Level 0 is the image (invalid pixels hold 0, which is below every depth a node can have, so an
/// invalid pixel makes a node neither free nor "seen beyond"); cell (i, j) of level L covers pixels
/// [i 2^L, (i+1) 2^L) x [j 2^L, (j+1) 2^L) clipped to the image.

#include <vector>

namespace leash::mapping::internal {

/// Depth bounds over a pixel rectangle [m]: min and max over its pixels (0 for an invalid pixel).
struct DepthBounds {
  float min = 0.0f;
  float max = 0.0f;
};

/// The pyramid; rebuilt per image, its memory reused.
class DepthPyramid {
 public:
  /// Rebuilds from `depth` (row-major, width * height, 0 = invalid). width, height >= 1.
  void build(const float* depth, int width, int height);
  /// Bounds over a superset of the pixels [u0, u1] x [v0, v1] (inclusive, inside the image,
  /// u0 <= u1, v0 <= v1): the cells of the finest level on which the rectangle spans at most 2 x 2.
  DepthBounds query(int u0, int u1, int v0, int v1) const;
  /// Largest depth of the image (0 if no pixel is valid).
  float maxDepth() const { return levels_.back().max.front(); }

 private:
  struct Level {
    int width = 0;
    int height = 0;
    std::vector<float> min;
    std::vector<float> max;
  };
  std::vector<Level> levels_;
  int num_levels_ = 0;
};

}  // namespace leash::mapping::internal
