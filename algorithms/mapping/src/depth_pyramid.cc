#include "depth_pyramid.h"

#include <algorithm>
#include <limits>

namespace leash::mapping::internal {
namespace {

/// out[i] = op(a[2i], a[2i+1], b[2i], b[2i+1]) over a coarse row (the last odd column repeated).
template <class Op>
void reduceRows(const float* a, const float* b, int fine_width, float* out, int coarse_width, Op op) {
  for (int i = 0; i < coarse_width; ++i) {
    const int i0 = 2 * i, i1 = std::min(2 * i + 1, fine_width - 1);
    out[i] = op(op(a[i0], a[i1]), op(b[i0], b[i1]));
  }
}

}  // namespace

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
  base.min_valid.resize(n);
  constexpr float kInf = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < n; ++i) base.min_valid[i] = depth[i] > 0.0f ? depth[i] : kInf;
  const auto fmin = [](float a, float b) { return std::min(a, b); };
  const auto fmax = [](float a, float b) { return std::max(a, b); };
  for (int l = 1; l < levels; ++l) {
    const Level& fine = levels_[static_cast<std::size_t>(l - 1)];
    Level& coarse = levels_[static_cast<std::size_t>(l)];
    coarse.width = (fine.width + 1) / 2;
    coarse.height = (fine.height + 1) / 2;
    const std::size_t m = static_cast<std::size_t>(coarse.width) * static_cast<std::size_t>(coarse.height);
    coarse.min.resize(m);
    coarse.min_valid.resize(m);
    coarse.max.resize(m);
    const std::size_t fw = static_cast<std::size_t>(fine.width), cw = static_cast<std::size_t>(coarse.width);
    for (int j = 0; j < coarse.height; ++j) {
      const std::size_t r0 = static_cast<std::size_t>(2 * j) * fw;
      const std::size_t r1 = static_cast<std::size_t>(std::min(2 * j + 1, fine.height - 1)) * fw;
      const std::size_t o = static_cast<std::size_t>(j) * cw;
      reduceRows(&fine.min[r0], &fine.min[r1], fine.width, &coarse.min[o], coarse.width, fmin);
      reduceRows(&fine.min_valid[r0], &fine.min_valid[r1], fine.width, &coarse.min_valid[o], coarse.width, fmin);
      reduceRows(&fine.max[r0], &fine.max[r1], fine.width, &coarse.max[o], coarse.width, fmax);
    }
  }
}

int DepthPyramid::levelFor(int u0, int u1, int v0, int v1) const {
  // The finest level on which the rectangle meets at most kMaxCells cells per axis: span <
  // (kMaxCells - 1) 2^l guarantees it, and depending on the alignment one level finer may do.
  const unsigned span = static_cast<unsigned>(std::max(u1 - u0, v1 - v0)) / (kMaxCells - 1);
  int l = std::min(span == 0 ? 0 : 32 - __builtin_clz(span), num_levels_ - 1);
  if (l > 0 && (u1 >> (l - 1)) - (u0 >> (l - 1)) < kMaxCells && (v1 >> (l - 1)) - (v0 >> (l - 1)) < kMaxCells) --l;
  return l;
}

DepthBounds DepthPyramid::query(int u0, int u1, int v0, int v1) const {
  const int l = levelFor(u0, u1, v0, v1);
  const Level& level = levels_[static_cast<std::size_t>(l)];
  const int i0 = u0 >> l, i1 = u1 >> l, j0 = v0 >> l, j1 = v1 >> l;
  const std::size_t w = static_cast<std::size_t>(level.width);
  DepthBounds out{std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity(), 0.0f};
  for (int j = j0; j <= j1; ++j) {
    const std::size_t row = static_cast<std::size_t>(j) * w;
    const float* min = &level.min[row];
    const float* min_valid = &level.min_valid[row];
    const float* max = &level.max[row];
    for (int i = i0; i <= i1; ++i) {
      out.min = std::min(out.min, min[i]);
      out.min_valid = std::min(out.min_valid, min_valid[i]);
      out.max = std::max(out.max, max[i]);
    }
  }
  return out;
}

float DepthPyramid::queryMinValid(int u0, int u1, int v0, int v1) const {
  const int l = levelFor(u0, u1, v0, v1);
  const Level& level = levels_[static_cast<std::size_t>(l)];
  const int i0 = u0 >> l, i1 = u1 >> l, j0 = v0 >> l, j1 = v1 >> l;
  const std::size_t w = static_cast<std::size_t>(level.width);
  float out = std::numeric_limits<float>::infinity();
  for (int j = j0; j <= j1; ++j) {
    const float* min_valid = &level.min_valid[static_cast<std::size_t>(j) * w];
    for (int i = i0; i <= i1; ++i) out = std::min(out, min_valid[i]);
  }
  return out;
}

}  // namespace leash::mapping::internal
