#pragma once
/// @file morton.h
/// Internal: 3D Morton (Z-order) codes of up to 10 bits per axis. Bit 3i of a code is bit i of x,
/// bit 3i+1 of y, bit 3i+2 of z, so the 8^h leaves of a node of height h are contiguous and the
/// children of node j are 8j .. 8j+7 (child k: x + (k & 1), y + (k >> 1 & 1), z + (k >> 2)).

#include <cstdint>

namespace leash::mapping::internal {

/// Spreads the low 10 bits of x to every third bit.
inline std::uint32_t spreadBits3(std::uint32_t x) {
  x &= 0x3ffu;
  x = (x | (x << 16)) & 0x030000ffu;
  x = (x | (x << 8)) & 0x0300f00fu;
  x = (x | (x << 4)) & 0x030c30c3u;
  x = (x | (x << 2)) & 0x09249249u;
  return x;
}

/// Inverse of spreadBits3: gathers every third bit (from bit 0).
inline std::uint32_t compactBits3(std::uint32_t x) {
  x &= 0x09249249u;
  x = (x ^ (x >> 2)) & 0x030c30c3u;
  x = (x ^ (x >> 4)) & 0x0300f00fu;
  x = (x ^ (x >> 8)) & 0xff0000ffu;
  x = (x ^ (x >> 16)) & 0x000003ffu;
  return x;
}

/// Morton code of (x, y, z), each in [0, 1024).
inline std::uint32_t mortonEncode(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  return spreadBits3(x) | (spreadBits3(y) << 1) | (spreadBits3(z) << 2);
}

}  // namespace leash::mapping::internal
