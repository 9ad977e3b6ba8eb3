#include "depth_pyramid.h"

#include <algorithm>

namespace leash::mapping::internal {

void DepthPyramid::build(const float* depth, int width, int height) {
  int levels = 1;
  for (int w = width, h = height; w > 1 || h > 1; w = (w + 1) / 2, h = (h + 1) / 2) ++levels;
  if (static_cast<int>(levels_.size()) < levels) levels_.resize(static_cast<std::size_t>(levels));
  num_levels_ = levels;
  Level& base = levels_[0];
  base.width = width;
  base.height = height;
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  base.min.assign(depth, depth + n);
  base.max.assign(depth, depth + n);
  for (int l = 1; l < levels; ++l) {
    const Level& fine = levels_[static_cast<std::size_t>(l - 1)];
    Level& coarse = levels_[static_cast<std::size_t>(l)];
    coarse.width = (fine.width + 1) / 2;
    coarse.height = (fine.height + 1) / 2;
    coarse.min.resize(static_cast<std::size_t>(coarse.width) * static_cast<std::size_t>(coarse.height));
    coarse.max.resize(coarse.min.size());
    for (int j = 0; j < coarse.height; ++j) {
      const int j0 = 2 * j, j1 = std::min(2 * j + 1, fine.height - 1);
      const float* min0 = &fine.min[static_cast<std::size_t>(j0) * static_cast<std::size_t>(fine.width)];
      const float* min1 = &fine.min[static_cast<std::size_t>(j1) * static_cast<std::size_t>(fine.width)];
      const float* max0 = &fine.max[static_cast<std::size_t>(j0) * static_cast<std::size_t>(fine.width)];
      const float* max1 = &fine.max[static_cast<std::size_t>(j1) * static_cast<std::size_t>(fine.width)];
      float* out_min = &coarse.min[static_cast<std::size_t>(j) * static_cast<std::size_t>(coarse.width)];
      float* out_max = &coarse.max[static_cast<std::size_t>(j) * static_cast<std::size_t>(coarse.width)];
      for (int i = 0; i < coarse.width; ++i) {
        const int i0 = 2 * i, i1 = std::min(2 * i + 1, fine.width - 1);
        out_min[i] = std::min(std::min(min0[i0], min0[i1]), std::min(min1[i0], min1[i1]));
        out_max[i] = std::max(std::max(max0[i0], max0[i1]), std::max(max1[i0], max1[i1]));
      }
    }
  }
}

DepthBounds DepthPyramid::query(int u0, int u1, int v0, int v1) const {
  const int span = std::max(u1 - u0, v1 - v0);
  // Cells of 2^L >= span pixels: the rectangle meets at most two per axis.
  int l = span <= 1 ? 0 : 32 - __builtin_clz(static_cast<unsigned>(span - 1));
  l = std::min(l, num_levels_ - 1);
  const Level& level = levels_[static_cast<std::size_t>(l)];
  const int i0 = u0 >> l, i1 = u1 >> l, j0 = v0 >> l, j1 = v1 >> l;
  const std::size_t w = static_cast<std::size_t>(level.width);
  const std::size_t a = static_cast<std::size_t>(j0) * w, b = static_cast<std::size_t>(j1) * w;
  const std::size_t c0 = static_cast<std::size_t>(i0), c1 = static_cast<std::size_t>(i1);
  DepthBounds out;
  out.min = std::min(std::min(level.min[a + c0], level.min[a + c1]), std::min(level.min[b + c0], level.min[b + c1]));
  out.max = std::max(std::max(level.max[a + c0], level.max[a + c1]), std::max(level.max[b + c0], level.max[b + c1]));
  return out;
}

}  // namespace leash::mapping::internal
