#pragma once
/// @file aoa_sensor.h
/// The description of the switched-array AoA sensor that the simulator, the recording format and
/// the estimators share: the array geometry, the TDM slot schedule, and one cycle of two-channel IQ.
///
/// Frames: the array frame A has its origin at the centre element, x forward (the robot's forward
/// axis when mounted without rotation), y left, z up. Bearings are counter-clockwise from +x_A in
/// radians; elevation is the angle above the x-y plane of A.

#include <complex>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "leash/core/time.h"

namespace leash {

/// Speed of light in vacuum [m/s].
inline constexpr double kSpeedOfLight = 299792458.0;

/// Element positions of the array in frame A. Indices 0..N-1 are the switched ring elements,
/// `reference_element` (normally N) is the centre antenna wired to channel 1.
struct ArrayGeometry {
  std::vector<Eigen::Vector3d> p_AE;  ///< element positions in frame A [m]
  int reference_element = 8;          ///< index into p_AE of the reference (channel 1) element

  /// The paper's 8+1 uniform circular array: `ring_elements` elements at angles 2 pi n / N on a
  /// circle of radius `radius_m` in the x-y plane, element 0 on +x, then the centre element.
  /// Throws std::invalid_argument if ring_elements < 3 or radius_m <= 0.
  static ArrayGeometry uniformCircular(int ring_elements, double radius_m);
  /// Radius giving adjacent-element spacing `spacing_m` on an N-element ring: d = 2 r sin(pi / N).
  static double ucaRadiusForSpacing(int ring_elements, double spacing_m);

  /// Number of ring (switched) elements: p_AE.size() - 1.
  int ringElements() const { return static_cast<int>(p_AE.size()) - 1; }
  /// Mean distance of the ring elements from the reference element [m].
  double ringRadius() const;
};

/// The repeating time-division schedule of the switched port (channel 0).
struct TdmSchedule {
  int slot_samples = 1024;            ///< samples per antenna slot
  int settle_samples = 64;            ///< samples discarded at the start of each slot (switch transient)
  std::vector<int> sequence{0, 1, 2, 3, 4, 5, 6, 7};  ///< ring element index per slot of one cycle
  int reference_element = 8;          ///< element on channel 1 (the centre antenna)
  std::int64_t first_slot_start = 0;  ///< sample index at which the first full slot begins

  /// Samples in one cycle: slot_samples * sequence.size().
  int cycleSamples() const { return slot_samples * static_cast<int>(sequence.size()); }
  /// Samples per slot that carry signal: slot_samples - settle_samples.
  int usableSamples() const { return slot_samples - settle_samples; }
  /// Throws std::invalid_argument naming the field if the schedule is inconsistent
  /// (slot_samples < 2, settle_samples outside [0, slot_samples), empty sequence, negative indices).
  void validate() const;
};

/// One full TDM cycle of two-channel complex baseband samples: sample 0 is the first sample of the
/// cycle's first slot. Channel 0 is the switched ring port, channel 1 the reference antenna.
struct AoaCycle {
  TimeNs t_ns = 0;                          ///< time of the cycle's first sample
  double sample_rate_hz = 1e6;              ///< complex sample rate of both channels [Hz]
  double center_frequency_hz = 2.44e9;      ///< receiver centre (LO) frequency [Hz]
  std::vector<std::complex<float>> ch0;     ///< switched port, cycleSamples() samples
  std::vector<std::complex<float>> ch1;     ///< reference antenna, same length
};

}  // namespace leash
