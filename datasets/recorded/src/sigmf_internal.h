#pragma once
// Internal helpers shared by the SigMF writer and reader: field names, byte-order-explicit sample
// coding, path handling. Not installed; not part of the public API.

#include <cmath>
#include <complex>
#include <cstdint>
#include <cstring>
#include <string>

namespace leash::recorded::internal {

inline constexpr const char* kSigmfVersion = "1.2.0";
inline constexpr const char* kSpatialVersion = "1.1.0";
inline constexpr const char* kLeashTdmVersion = "1.0.0";
inline constexpr double kDefaultCi16Scale = 32767.0;

/// Splits a user path into NAME.sigmf-meta and NAME.sigmf-data (accepts NAME, NAME.sigmf-meta,
/// NAME.sigmf-data).
struct SigmfPaths {
  std::string meta;
  std::string data;
};
inline SigmfPaths sigmfPaths(const std::string& path) {
  auto endsWith = [&](const char* suffix) {
    const std::size_t n = std::strlen(suffix);
    return path.size() >= n && path.compare(path.size() - n, n, suffix) == 0;
  };
  std::string base = path;
  if (endsWith(".sigmf-meta") || endsWith(".sigmf-data")) base = path.substr(0, path.size() - 11);
  return {base + ".sigmf-meta", base + ".sigmf-data"};
}

// Little-endian coding written byte by byte, so the file format does not depend on the host.
inline void putU32Le(unsigned char* p, std::uint32_t u) {
  p[0] = static_cast<unsigned char>(u);
  p[1] = static_cast<unsigned char>(u >> 8);
  p[2] = static_cast<unsigned char>(u >> 16);
  p[3] = static_cast<unsigned char>(u >> 24);
}
inline std::uint32_t getU32Le(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
inline void putF32Le(unsigned char* p, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  putU32Le(p, u);
}
inline float getF32Le(const unsigned char* p) {
  const std::uint32_t u = getU32Le(p);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
inline void putI16Le(unsigned char* p, std::int16_t v) {
  const auto u = static_cast<std::uint16_t>(v);
  p[0] = static_cast<unsigned char>(u);
  p[1] = static_cast<unsigned char>(u >> 8);
}
inline std::int16_t getI16Le(const unsigned char* p) {
  const auto u = static_cast<std::uint16_t>(static_cast<std::uint16_t>(p[0]) | (static_cast<std::uint16_t>(p[1]) << 8));
  return static_cast<std::int16_t>(u);
}

/// float -> int16 counts: x * scale, rounded to nearest, saturated to [-32768, 32767], NaN -> 0.
inline std::int16_t quantizeCi16(float x, double scale) {
  const double v = static_cast<double>(x) * scale;
  if (std::isnan(v)) return 0;
  if (v >= 32767.0) return 32767;
  if (v <= -32768.0) return -32768;
  return static_cast<std::int16_t>(std::lround(v));
}

}  // namespace leash::recorded::internal
