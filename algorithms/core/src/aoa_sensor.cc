#include "leash/core/aoa_sensor.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "leash/core/angles.h"

namespace leash {

ArrayGeometry ArrayGeometry::uniformCircular(int ring_elements, double radius_m) {
  if (ring_elements < 3)
    throw std::invalid_argument("ArrayGeometry: ring_elements must be >= 3, got " + std::to_string(ring_elements));
  if (!(radius_m > 0)) throw std::invalid_argument("ArrayGeometry: radius_m must be > 0");
  ArrayGeometry g;
  g.p_AE.reserve(ring_elements + 1);
  for (int n = 0; n < ring_elements; ++n) {
    const double gamma = kTwoPi * n / ring_elements;
    g.p_AE.emplace_back(radius_m * std::cos(gamma), radius_m * std::sin(gamma), 0.0);
  }
  g.p_AE.emplace_back(0.0, 0.0, 0.0);
  g.reference_element = ring_elements;
  return g;
}

double ArrayGeometry::ucaRadiusForSpacing(int ring_elements, double spacing_m) {
  return spacing_m / (2.0 * std::sin(kPi / ring_elements));
}

double ArrayGeometry::ringRadius() const {
  if (p_AE.size() < 2) return 0.0;
  const Eigen::Vector3d c = p_AE[reference_element];
  double sum = 0;
  int n = 0;
  for (int i = 0; i < static_cast<int>(p_AE.size()); ++i) {
    if (i == reference_element) continue;
    sum += (p_AE[i] - c).head<2>().norm();
    ++n;
  }
  return sum / n;
}

void TdmSchedule::validate() const {
  if (slot_samples < 2) throw std::invalid_argument("slot_samples: expected an integer >= 2, got " + std::to_string(slot_samples));
  if (settle_samples < 0 || settle_samples >= slot_samples)
    throw std::invalid_argument("settle_samples: expected an integer in [0, slot_samples), got " +
                                std::to_string(settle_samples));
  if (sequence.empty()) throw std::invalid_argument("sequence: expected at least one element index");
  for (int e : sequence)
    if (e < 0) throw std::invalid_argument("sequence: element indices must be >= 0, got " + std::to_string(e));
  if (reference_element < 0) throw std::invalid_argument("reference_element: expected an integer >= 0");
  if (first_slot_start < 0) throw std::invalid_argument("first_slot_start: expected an integer >= 0");
}

}  // namespace leash
