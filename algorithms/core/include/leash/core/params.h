#pragma once
/// @file params.h
/// Field reflection for Params structs, and the range checks every `validate()` starts from.
///
/// A Params struct lists its fields once, in a `visit` member template:
/// @code
/// struct BeaconParams {
///   double frequency_hz = 2.44e9;  //!< carrier frequency [Hz]
///   int num_elements = 8;
///   template <class V> void visit(V& v) {
///     v.field("frequency_hz", frequency_hz, "carrier frequency of the CW beacon [Hz]",
///             params::inRange(1e8, 1e11));
///     v.field("num_elements", num_elements, "ring elements", params::atLeast(3));
///   }
///   void validate() const { params::checkFields(*this); /* then cross-field checks */ }
/// };
/// @endcode
/// Visitors (the YAML reader, the JSON writer, the field documentation, the range checker) are
/// classes with these members:
/// - `field(name, T& value, doc, FieldOpts = {})` for bool, int, int64_t, double, std::string,
///   std::vector<double|int|std::string>, a nested Params struct, or std::vector of one;
/// - `choice(name, E& value, const Choices<E>&, doc, FieldOpts = {})` for an enum spelled as a string.
/// The YAML keys are the field names, so a spec reads like the struct.

#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "leash/core/error.h"

namespace leash::params {

/// Constraints and flags attached to one field. Numeric bounds apply to numbers and to each element
/// of a numeric vector; `required` means the field has no default and must be given.
struct FieldOpts {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_inclusive = true;
  bool max_inclusive = true;
  bool required = false;

  /// The same constraints, with `required` set.
  FieldOpts req() const {
    FieldOpts o = *this;
    o.required = true;
    return o;
  }
  /// True if `x` is finite and satisfies the numeric bounds (no field takes NaN or an infinity).
  bool admits(double x) const;
  /// The bounds in words, e.g. "a number in [0, 1]", "an integer > 0"; `integral` picks the noun.
  std::string describe(bool integral) const;
};

/// No constraint.
inline FieldOpts any() { return {}; }
/// The field must be given (no default).
inline FieldOpts required() { return FieldOpts{}.req(); }
/// x >= lo.
inline FieldOpts atLeast(double lo) { FieldOpts o; o.min = lo; return o; }
/// x > lo.
inline FieldOpts greaterThan(double lo) { FieldOpts o; o.min = lo; o.min_inclusive = false; return o; }
/// x <= hi.
inline FieldOpts atMost(double hi) { FieldOpts o; o.max = hi; return o; }
/// lo <= x <= hi.
inline FieldOpts inRange(double lo, double hi) { FieldOpts o; o.min = lo; o.max = hi; return o; }
/// lo < x <= hi.
inline FieldOpts inHalfOpenRange(double lo, double hi) {
  FieldOpts o = inRange(lo, hi);
  o.min_inclusive = false;
  return o;
}

/// The spelling of each value of an enum, as written in YAML.
template <class E>
using Choices = std::vector<std::pair<E, const char*>>;

/// Spelling of `value` in `choices` ("?" if absent, which only a bug can cause).
template <class E>
const char* choiceName(const Choices<E>& choices, E value) {
  for (const auto& [e, name] : choices)
    if (e == value) return name;
  return "?";
}

/// "a|b|c" for error messages and docs.
template <class E>
std::string choiceList(const Choices<E>& choices) {
  std::string s;
  for (const auto& c : choices) s += (s.empty() ? "" : "|") + std::string(c.second);
  return s;
}

/// Formats a number the way error messages quote values (shortest round-trip-ish form).
std::string formatNumber(double x);

template <class T, class = void>
struct IsParams : std::false_type {};
/// True for structs with a `visit` member template and a `validate()`.
template <class T>
struct IsParams<T, std::void_t<decltype(std::declval<const T&>().validate())>> : std::true_type {};

template <class T>
struct IsVector : std::false_type {};
template <class T, class A>
struct IsVector<std::vector<T, A>> : std::true_type {};

/// Visitor that checks each field's bounds and calls `validate()` of nested structs,
/// throwing ParamError naming the (dotted) field and its value.
class BoundsChecker {
 public:
  template <class T>
  void field(const char* name, const T& value, const char* /*doc*/, FieldOpts opts = {}) {
    check(name, value, opts);
  }
  template <class E>
  void choice(const char*, const E&, const Choices<E>&, const char*, FieldOpts = {}) {}

 private:
  template <class T>
  void check(const std::string& name, const T& value, const FieldOpts& opts) {
    if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::string>) {
      (void)name, (void)value, (void)opts;
    } else if constexpr (std::is_arithmetic_v<T>) {
      if (!opts.admits(static_cast<double>(value)))
        throw ParamError(name, "expected " + opts.describe(std::is_integral_v<T>) + ", got " +
                                   formatNumber(static_cast<double>(value)));
    } else if constexpr (IsVector<T>::value) {
      for (std::size_t i = 0; i < value.size(); ++i)
        check(name + "[" + std::to_string(i) + "]", value[i], opts);
    } else if constexpr (IsParams<T>::value) {
      try {
        value.validate();
      } catch (const ParamError& e) {
        throw e.prefixed(name);
      }
    }
  }
};

/// Checks the declared bounds of every field of `p` (recursing into nested Params) and throws
/// ParamError for the first violation. Every Params::validate() starts with this.
template <class P>
void checkFields(const P& p) {
  BoundsChecker checker;
  const_cast<P&>(p).visit(checker);  // visit() is non-const so readers can share it; checker only reads
}

}  // namespace leash::params
