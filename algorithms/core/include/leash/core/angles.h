#pragma once
/// @file angles.h
/// Angle helpers. Bearings in leash are radians, counter-clockwise from the +x (forward) axis of
/// the frame they are expressed in; degrees appear only where the paper speaks in degrees.

#include <cmath>
#include <vector>

namespace leash {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2.0 * kPi;

/// Degrees -> radians.
constexpr double deg2rad(double deg) { return deg * kPi / 180.0; }
/// Radians -> degrees.
constexpr double rad2deg(double rad) { return rad * 180.0 / kPi; }

/// Wraps an angle to [-pi, pi).
inline double wrapToPi(double a) {
  a = std::fmod(a + kPi, kTwoPi);
  if (a < 0) a += kTwoPi;
  return a - kPi;
}

/// Wraps an angle to [0, 2 pi).
inline double wrapTo2Pi(double a) {
  a = std::fmod(a, kTwoPi);
  if (a < 0) a += kTwoPi;
  return a;
}

/// Signed smallest difference a - b, in [-pi, pi).
inline double angleDiff(double a, double b) { return wrapToPi(a - b); }

/// Wraps degrees to [-180, 180).
inline double wrapTo180(double deg) { return rad2deg(wrapToPi(deg2rad(deg))); }

}  // namespace leash
