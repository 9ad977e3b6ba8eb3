#pragma once
/// @file rng.h
/// Named random streams. Every random draw in leash comes from an Rng built from (seed, component
/// name), so the same seed reproduces a run bit for bit, and adding a component (a new stream name)
/// does not change the draws any other component sees. There is no global random state.
///
/// The generator is xoshiro256** seeded through SplitMix64 from a 64-bit FNV-1a hash of the name
/// mixed with the seed; normal variates use the Marsaglia polar method. Both are specified here
/// (not left to the standard library's implementation-defined distributions), so streams are the
/// same with any compiler.

#include <complex>
#include <cstdint>
#include <string>
#include <string_view>

namespace leash {

/// A deterministic random stream for one (seed, component) pair. Not thread-safe; give each
/// component its own stream (derive sub-streams with `child`).
class Rng {
 public:
  /// The stream of component `name` under experiment seed `seed`.
  Rng(std::uint64_t seed, std::string_view name);

  /// A sub-stream, e.g. one per person or per antenna: same as Rng(seed, name + "/" + sub).
  Rng child(std::string_view sub) const;

  /// Uniform 64-bit integer.
  std::uint64_t nextU64();
  /// Uniform in [0, 1) with 53 random bits.
  double uniform();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [lo, hi] (inclusive); requires lo <= hi.
  std::int64_t uniformInt(std::int64_t lo, std::int64_t hi);
  /// Standard normal N(0, 1).
  double normal();
  /// N(mean, stddev^2).
  double normal(double mean, double stddev) { return mean + stddev * normal(); }
  /// Circular complex normal with E|z|^2 = variance (each of I and Q has variance / 2).
  std::complex<double> complexNormal(double variance = 1.0);
  /// True with probability p.
  bool bernoulli(double p) { return uniform() < p; }

  /// The seed and name this stream was built from (for logs).
  std::uint64_t seed() const { return seed_; }
  std::string_view name() const { return name_; }

 private:
  std::uint64_t s_[4];
  std::uint64_t seed_;
  std::string name_;
  double spare_normal_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace leash
