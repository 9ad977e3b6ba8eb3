#include "leash/aoa/median_filter.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "leash/core/angles.h"

namespace leash::aoa {

CircularMedianFilter::CircularMedianFilter(int window) {
  if (window < 1)
    throw std::invalid_argument("CircularMedianFilter: window must be >= 1, got " + std::to_string(window));
  buffer_.assign(window, 0.0);
}

double CircularMedianFilter::push(double bearing_rad) {
  const int n = static_cast<int>(buffer_.size());
  buffer_[next_] = wrapToPi(bearing_rad);
  const int newest = next_;
  next_ = (next_ + 1) % n;
  if (count_ < n) ++count_;
  // Candidates in order newest first, so a tie keeps the most recent sample.
  double best = buffer_[newest];
  double best_cost = std::numeric_limits<double>::infinity();
  for (int age = 0; age < count_; ++age) {
    const double c = buffer_[(newest - age + n) % n];
    double cost = 0;
    for (int i = 0; i < count_; ++i) cost += std::abs(angleDiff(buffer_[i], c));
    if (cost < best_cost - 1e-12) {
      best_cost = cost;
      best = c;
    }
  }
  return best;
}

void CircularMedianFilter::reset() {
  count_ = 0;
  next_ = 0;
}

}  // namespace leash::aoa
