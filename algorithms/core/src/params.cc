#include "leash/core/params.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace leash::params {

bool FieldOpts::admits(double x) const {
  if (!std::isfinite(x)) return false;
  if (min_inclusive ? x < min : x <= min) return false;
  if (max_inclusive ? x > max : x >= max) return false;
  return true;
}

std::string FieldOpts::describe(bool integral) const {
  const std::string noun = integral ? "an integer" : "a number";
  const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  if (has_min && has_max)
    return noun + " in " + (min_inclusive ? "[" : "(") + formatNumber(min) + ", " + formatNumber(max) +
           (max_inclusive ? "]" : ")");
  if (has_min) return noun + (min_inclusive ? " >= " : " > ") + formatNumber(min);
  if (has_max) return noun + (max_inclusive ? " <= " : " < ") + formatNumber(max);
  return integral ? "an integer" : "a finite number";
}

std::string formatNumber(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

}  // namespace leash::params
