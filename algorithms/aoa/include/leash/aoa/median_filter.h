#pragma once
/// @file median_filter.h
/// The paper's three-step median filter on the bearing ("Signal Processing": "a three-step median
/// filter on the measurement"), done on the circle so that it works across the +-180 deg wrap.

#include <vector>

namespace leash::aoa {

/// Circular median of the last `window` bearings: the sample that minimises the sum of absolute
/// angular distances to the others (ties go to the most recent sample). With fewer than `window`
/// samples pushed it uses the ones it has. E.g. 179, -179, 178 deg -> 179 deg.
class CircularMedianFilter {
 public:
  /// Throws std::invalid_argument if window < 1.
  explicit CircularMedianFilter(int window = 3);
  /// Adds a bearing [rad, any range] and returns the median of the window [rad, in [-pi, pi)].
  double push(double bearing_rad);
  /// Forgets all samples.
  void reset();
  /// Window length.
  int window() const { return static_cast<int>(buffer_.size()); }

 private:
  std::vector<double> buffer_;  // ring buffer of wrapped bearings
  int count_ = 0;               // samples held (<= window)
  int next_ = 0;                // slot the next sample goes to
};

}  // namespace leash::aoa
