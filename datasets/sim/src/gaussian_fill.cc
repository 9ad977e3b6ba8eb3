#include "gaussian_fill.h"

#include <algorithm>
#include <cstdint>

#include <Eigen/Core>

namespace leash::sim::internal {
namespace {

constexpr std::size_t kBlock = 1024;
constexpr double kTwoPow32 = 4294967296.0;
constexpr double kPiD = 3.14159265358979323846;

// One block: radius and angle from one 64-bit word per sample, then vectorised log/sqrt/sin/cos.
void block(Rng& rng, float sigma, std::size_t n, float* re, float* im, float* u1, float* u2) {
  constexpr float kScale = static_cast<float>(1.0 / kTwoPow32);
  constexpr float kAngleScale = static_cast<float>(2.0 * kPiD / kTwoPow32);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t w = rng.nextU64();
    // Signed 64-bit -> float is one instruction; the +0.5 keeps u1 > 0 (log finite).
    u1[i] = (static_cast<float>(static_cast<std::int64_t>(w >> 32)) + 0.5f) * kScale;
    u2[i] = static_cast<float>(static_cast<std::int64_t>(w & 0xffffffffULL)) * kAngleScale - static_cast<float>(kPiD);
  }
  using Arr = Eigen::Map<Eigen::ArrayXf>;
  Arr a1(u1, static_cast<Eigen::Index>(n)), a2(u2, static_cast<Eigen::Index>(n));
  Arr r(re, static_cast<Eigen::Index>(n)), q(im, static_cast<Eigen::Index>(n));
  a1 = (a1.log() * -2.0f).sqrt() * sigma;  // radius, in place
  r = a1 * a2.cos();
  q = a1 * a2.sin();
}

}  // namespace

void fillComplexGaussian(Rng& rng, float sigma, std::complex<float>* out, std::size_t n, std::vector<float>& scratch) {
  scratch.resize(4 * kBlock);
  float* re = scratch.data();
  float* im = re + kBlock;
  float* u1 = im + kBlock;
  float* u2 = u1 + kBlock;
  for (std::size_t start = 0; start < n; start += kBlock) {
    const std::size_t m = std::min(kBlock, n - start);
    block(rng, sigma, m, re, im, u1, u2);
    for (std::size_t i = 0; i < m; ++i) out[start + i] = {re[i], im[i]};
  }
}

void fillRealGaussian(Rng& rng, double sigma, double* out, std::size_t n, std::vector<float>& scratch) {
  scratch.resize(4 * kBlock);
  float* re = scratch.data();
  float* im = re + kBlock;
  float* u1 = im + kBlock;
  float* u2 = u1 + kBlock;
  for (std::size_t start = 0; start < n; start += 2 * kBlock) {
    const std::size_t m = std::min(2 * kBlock, n - start);
    const std::size_t pairs = (m + 1) / 2;
    block(rng, 1.0f, pairs, re, im, u1, u2);
    for (std::size_t i = 0; i < m; ++i) out[start + i] = sigma * static_cast<double>(i % 2 == 0 ? re[i / 2] : im[i / 2]);
  }
}

}  // namespace leash::sim::internal
