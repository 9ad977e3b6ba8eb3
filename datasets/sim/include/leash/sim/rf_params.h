#pragma once
/// @file rf_params.h
/// Parameters of the RF scenario simulated for the paper's switched 8+1 AoA sensor (the `scenario:`
/// section of an AoA experiment spec; the YAML keys are the field names below).
///
/// Frames (see datasets/sim/README.md):
/// - Robot frame R: x forward, y left, z up, origin on the ground (core/messages.h: below the base
///   centre). An RF scenario on its own (the `aoa` kind) has no base, and the array centre stands
///   directly above R's origin; in a scene the array sits at its mount (rf_world.h `array_x_m`,
///   `array_y_m`). Every `height_m` below is a height above the ground plane z_R = 0.
/// - Array frame A (leash/core/aoa_sensor.h): origin at the centre (reference) element, i.e. R raised
///   by `array.height_m` and rotated about z by `array.yaw_offset_deg`.
/// Horizontal distances (`distance_m`) are measured from the array centre, azimuths in the robot
/// frame, counter-clockwise from +x_R, in degrees.
///
/// The defaults describe the paper's sensor on ANYmal in the open (beacon 3 m away in the array plane,
/// ground reflection, weak diffuse scattering, realistic calibration residuals, no walls, no
/// interferer). `RfScenarioParams::ideal()` gives the textbook case (free space, no impairments).

#include <vector>

#include "leash/core/params.h"

namespace leash::sim {

/// The CW beacon carried by the leader.
struct RfBeaconParams {
  double frequency_hz = 2.44e9;   ///< nominal beacon carrier [Hz]
  double tone_offset_hz = 50e3;   ///< beacon carrier minus receiver LO [Hz]; the tone's baseband frequency
  double tx_power_dbm = 0.0;      ///< transmit power [dBm] (link_budget mode only)
  double antenna_gain_dbi = 0.0;  ///< beacon antenna gain [dBi] (link_budget mode only)
  double distance_m = 3.0;        ///< horizontal distance from the array centre [m]
  double height_m = 0.7;          ///< height above the ground [m]

  template <class V>
  void visit(V& v) {
    v.field("frequency_hz", frequency_hz,
            "nominal beacon carrier [Hz]; 2.44 GHz is the middle of the 2.4 GHz ISM band the paper uses",
            params::inRange(1e8, 1e11));
    v.field("tone_offset_hz", tone_offset_hz,
            "beacon carrier minus receiver LO [Hz]; 50 kHz keeps the tone away from the SDR's DC spike",
            params::inRange(-1e9, 1e9));
    v.field("tx_power_dbm", tx_power_dbm,
            "beacon transmit power [dBm], link_budget mode only; 0 dBm is the paper's upper bound",
            params::inRange(-100, 40));
    v.field("antenna_gain_dbi", antenna_gain_dbi,
            "beacon antenna gain [dBi], link_budget mode only; 0 dBi for a small handheld whip",
            params::inRange(-40, 30));
    v.field("distance_m", distance_m,
            "horizontal distance of the beacon from the array centre [m]; 3 m is a typical follow distance",
            params::greaterThan(0));
    v.field("height_m", height_m,
            "beacon height above the ground [m]; 0.7 m = array.height_m puts it in the array plane (paper's "
            "best case)",
            params::greaterThan(0));
  }
  void validate() const { params::checkFields(*this); }
};

/// The 8+1 uniform circular array mounted on the robot.
struct RfArrayParams {
  int ring_elements = 8;             ///< switched ring elements N (the centre element is index N)
  double spacing_wavelengths = 0.5;  ///< adjacent ring spacing in carrier wavelengths
  double height_m = 0.7;             ///< array plane above the ground [m]
  double yaw_offset_deg = 0.0;       ///< mounting yaw of frame A relative to R [deg]
  double antenna_gain_dbi = 2.0;     ///< element gain [dBi] (link_budget mode only)

  template <class V>
  void visit(V& v) {
    v.field("ring_elements", ring_elements, "switched ring elements; the paper's array has 8 (plus the centre)",
            params::inRange(3, 64));
    v.field("spacing_wavelengths", spacing_wavelengths,
            "adjacent ring spacing in carrier wavelengths; 0.5 (the paper's lambda / 2) gives r = 0.0803 m with 8 "
            "elements at 2.44 GHz",
            params::inRange(0.05, 4));
    v.field("height_m", height_m,
            "array plane above the ground [m]; 0.7 m for an array on top of ANYmal's body",
            params::greaterThan(0));
    v.field("yaw_offset_deg", yaw_offset_deg,
            "mounting yaw of the array frame relative to the robot frame [deg, CCW]; 0 = aligned",
            params::inRange(-360, 360));
    v.field("antenna_gain_dbi", antenna_gain_dbi,
            "element antenna gain [dBi], link_budget mode only; 2 dBi for a monopole",
            params::inRange(-40, 30));
  }
  void validate() const { params::checkFields(*this); }
};

/// The two-channel coherent SDR and the switching matrix.
struct RfReceiverParams {
  double sample_rate_hz = 1e6;              ///< complex sample rate of both channels [Hz]
  int slot_samples = 1024;                  ///< samples per antenna slot
  int settle_samples = 64;                  ///< samples the estimator discards at each slot start
  double switch_jitter_std_samples = 0.5;   ///< std of the switching instant [samples]
  double switch_transient_samples = 2.0;    ///< settling time constant of the switch [samples]
  double phase_noise_linewidth_hz = 5.0;    ///< Wiener phase noise linewidth of the LO [Hz]
  double cfo_hz = 0.0;                      ///< fixed beacon-vs-LO frequency offset [Hz]
  double cfo_std_hz = 1000.0;               ///< std of the per-seed frequency offset draw [Hz]
  int switch_stride = 1;                    ///< slot k switches in ring element (k * stride) mod N

  template <class V>
  void visit(V& v) {
    v.field("sample_rate_hz", sample_rate_hz,
            "complex sample rate of both channels [Hz]; 1 MS/s is plenty for a CW tone and cheap to process",
            params::inRange(1e3, 1e9));
    v.field("slot_samples", slot_samples,
            "samples per antenna slot; 1024 at 1 MS/s = 8.2 ms per 8-slot cycle, well inside the 5 Hz update",
            params::inRange(2, 1 << 24));
    v.field("settle_samples", settle_samples,
            "samples discarded at each slot start (switch transient and jitter); 64 = 6 % of a slot",
            params::atLeast(0));
    v.field("switch_jitter_std_samples", switch_jitter_std_samples,
            "std of the per-switch timing jitter of the switching instant [samples]; 0.5 for GPIO-timed "
            "switching; draws are clipped at 4 std",
            params::atLeast(0));
    v.field("switch_transient_samples", switch_transient_samples,
            "time constant of the switch's exponential settling from the previous to the new element "
            "[samples]; 0 = ideal switch; 2 samples = 2 us, an RF switch plus filter",
            params::inRange(0, 1e6));
    v.field("phase_noise_linewidth_hz", phase_noise_linewidth_hz,
            "Wiener phase noise linewidth common to both channels (beacon plus LO) [Hz]; 0 = none; 5 Hz for "
            "TCXO-based synthesizers",
            params::inRange(0, 1e6));
    v.field("cfo_hz", cfo_hz,
            "fixed carrier frequency offset of the beacon against the LO, on top of tone_offset_hz [Hz]",
            params::inRange(-1e9, 1e9));
    v.field("cfo_std_hz", cfo_std_hz,
            "std of the per-seed random carrier frequency offset [Hz]; 1 kHz = 0.4 ppm at 2.44 GHz "
            "(two TCXOs)",
            params::atLeast(0));
    v.field("switch_stride", switch_stride,
            "TDM order: slot k of a cycle switches in ring element (k * switch_stride) mod ring_elements; 1 = ring "
            "order 0, 1, ..., N-1 (the paper's sensor); 3 on 8 elements = 0, 3, 6, 1, 4, 7, 2, 5, which spreads "
            "the consecutive slots an interference burst covers around the ring instead of over one arc; must "
            "share no factor with ring_elements",
            params::atLeast(1));
  }
  /// Field bounds, then: settle_samples < slot_samples, switch_jitter_std_samples <= slot_samples / 16.
  void validate() const;
};

/// How the noise level is set.
enum class RfNoiseMode {
  kSnr,         ///< per-sample SNR of the direct path at the reference element = snr_db, any distance
  kLinkBudget,  ///< SNR from the Friis free-space link budget and kTB noise; falls off with distance
};

/// Spellings of RfNoiseMode in YAML: "snr", "link_budget".
const params::Choices<RfNoiseMode>& rfNoiseModeChoices();

/// Receiver noise.
struct RfNoiseParams {
  RfNoiseMode mode = RfNoiseMode::kSnr;  ///< how the noise level is set
  double snr_db = 20.0;                  ///< per-sample per-channel SNR of the direct path [dB] (mode snr)
  double noise_figure_db = 6.0;          ///< receiver noise figure [dB] (mode link_budget)
  double temperature_k = 290.0;          ///< noise temperature [K] (mode link_budget)
  double cable_loss_db = 1.0;            ///< cable and switch loss [dB] (mode link_budget)

  template <class V>
  void visit(V& v) {
    v.choice("mode", mode, rfNoiseModeChoices(),
             "snr: fixed per-sample SNR at any distance; link_budget: Friis free-space loss and kTB noise");
    v.field("snr_db", snr_db,
            "per-sample, per-channel beacon-to-noise ratio of the direct path at the reference element [dB], "
            "mode snr; 20 dB per sample is ~50 dB after averaging a slot",
            params::inRange(-100, 200));
    v.field("noise_figure_db", noise_figure_db,
            "receiver noise figure [dB], mode link_budget; 6 dB is a typical B210 figure at 2.4 GHz",
            params::inRange(0, 50));
    v.field("temperature_k", temperature_k, "noise temperature [K], mode link_budget; 290 K is the standard",
            params::greaterThan(0));
    v.field("cable_loss_db", cable_loss_db,
            "cable and switching-matrix loss [dB], mode link_budget; 1 dB for short cables and one switch",
            params::inRange(0, 100));
  }
  void validate() const { params::checkFields(*this); }
};

/// The flat ground below the robot (plane z_R = 0), modelled by an image source.
struct RfGroundParams {
  bool enabled = true;                  ///< add the ground-reflected path
  double reflection_magnitude = 0.3;    ///< |reflection coefficient|
  double reflection_phase_deg = 180.0;  ///< phase of the reflection coefficient [deg]

  template <class V>
  void visit(V& v) {
    v.field("enabled", enabled, "add the ground-reflected path (image source below the ground plane)");
    v.field("reflection_magnitude", reflection_magnitude,
            "magnitude of the ground reflection coefficient; 0.3 for dry soil/concrete, vertical polarisation, "
            "at the ~25 deg grazing angle of a 3 m link",
            params::inRange(0, 1));
    v.field("reflection_phase_deg", reflection_phase_deg,
            "phase of the ground reflection coefficient [deg]; 180 below the Brewster angle",
            params::inRange(-360, 360));
  }
  void validate() const { params::checkFields(*this); }
};

/// A vertical, infinite, planar wall (image source).
struct RfWallParams {
  double distance_m = 1.0;              ///< perpendicular distance from the array centre [m]
  double azimuth_deg = 90.0;            ///< direction of the wall's normal from the array (robot frame) [deg]
  double reflection_magnitude = 0.6;    ///< |reflection coefficient|
  double reflection_phase_deg = 180.0;  ///< phase of the reflection coefficient [deg]
  double transmission_loss_db = 10.0;   ///< loss of paths through the wall [dB]

  template <class V>
  void visit(V& v) {
    v.field("distance_m", distance_m,
            "perpendicular distance of the wall from the array centre [m]; must exceed the ring radius",
            params::greaterThan(0));
    v.field("azimuth_deg", azimuth_deg,
            "direction of the wall's normal seen from the array, robot frame, CCW from +x [deg]; 90 = wall on "
            "the left",
            params::inRange(-360, 360));
    v.field("reflection_magnitude", reflection_magnitude,
            "magnitude of the wall's reflection coefficient; 0.6 for concrete at 2.4 GHz (0.8-0.9 for metal)",
            params::inRange(0, 1));
    v.field("reflection_phase_deg", reflection_phase_deg,
            "phase of the wall's reflection coefficient [deg]; 180 for a dielectric or metal wall",
            params::inRange(-360, 360));
    v.field("transmission_loss_db", transmission_loss_db,
            "attenuation of every path when the beacon is behind the wall [dB]; 10 dB for an interior wall",
            params::inRange(0, 200));
  }
  void validate() const { params::checkFields(*this); }
};

/// Static point scatterers: the diffuse multipath of real scenes, drawn per seed ("rf/scatterers").
struct RfScattererParams {
  int count = 8;                ///< number of point scatterers (0 = none)
  double min_distance_m = 1.0;  ///< minimum horizontal distance from the array centre [m]
  double max_distance_m = 8.0;  ///< maximum horizontal distance from the array centre [m]
  double min_height_m = 0.0;    ///< minimum height above the ground [m]
  double max_height_m = 2.5;    ///< maximum height above the ground [m]
  double power_db = -15.0;      ///< total scattered power relative to the free-space direct path [dB]

  template <class V>
  void visit(V& v) {
    v.field("count", count, "number of static point scatterers, drawn per seed; 0 = no diffuse multipath",
            params::inRange(0, 10000));
    v.field("min_distance_m", min_distance_m,
            "minimum horizontal distance of a scatterer from the array centre [m]; 1 m keeps them off the "
            "robot",
            params::greaterThan(0));
    v.field("max_distance_m", max_distance_m,
            "maximum horizontal distance of a scatterer from the array centre [m]; 8 m covers a room or a yard",
            params::greaterThan(0));
    v.field("min_height_m", min_height_m, "minimum scatterer height above the ground [m]", params::atLeast(0));
    v.field("max_height_m", max_height_m,
            "maximum scatterer height above the ground [m]; 2.5 m = people, furniture, trees", params::atLeast(0));
    v.field("power_db", power_db,
            "total diffuse scattered power at the reference element relative to the free-space direct path "
            "[dB]; -15 dB for an open outdoor scene",
            params::inRange(-200, 40));
  }
  /// Field bounds, then min <= max for distance and height.
  void validate() const;
};

/// Coupling levels at or below this value [dB] switch the coupling off exactly (coefficient 0).
inline constexpr double kRfCouplingOffDb = -200.0;

/// Per-element hardware errors (drawn per seed from "rf/hardware") and mutual coupling.
struct RfHardwareParams {
  double gain_error_std_db = 0.5;            ///< std of the per-element gain error [dB]
  double phase_error_std_deg = 3.0;          ///< std of the per-element phase error [deg]
  double position_error_std_m = 0.001;       ///< std of each coordinate of an element's position error [m]
  double coupling_db = -20.0;                ///< coupling to each adjacent ring element [dB]
  double coupling_phase_deg = -130.0;        ///< phase of the adjacent-element coupling [deg]
  double reference_coupling_db = -25.0;      ///< ring-to-centre coupling [dB]
  double reference_coupling_phase_deg = 0.0;  ///< phase of the ring-to-centre coupling [deg]

  template <class V>
  void visit(V& v) {
    v.field("gain_error_std_db", gain_error_std_db,
            "std of the per-element gain calibration residual [dB]; 0.5 dB after a bench calibration",
            params::inRange(0, 20));
    v.field("phase_error_std_deg", phase_error_std_deg,
            "std of the per-element phase calibration residual [deg]; 3 deg after a bench calibration",
            params::inRange(0, 180));
    v.field("position_error_std_m", position_error_std_m,
            "std of each coordinate of an element's position error [m]; 1 mm for a machined mount",
            params::inRange(0, 0.1));
    v.field("coupling_db", coupling_db,
            "mutual coupling to each adjacent ring element [dB], C = I + c * neighbours; -20 dB is a residual "
            "for lambda/2 monopoles; -200 = none (exactly)",
            params::inRange(kRfCouplingOffDb, 0));
    v.field("coupling_phase_deg", coupling_phase_deg,
            "phase of the adjacent-element coupling [deg]; about -130 deg for lambda/2 spaced monopoles",
            params::inRange(-360, 360));
    v.field("reference_coupling_db", reference_coupling_db,
            "coupling between each ring element and the centre element [dB]; -25 dB (0.65 lambda apart); "
            "-200 = none (exactly)",
            params::inRange(kRfCouplingOffDb, 0));
    v.field("reference_coupling_phase_deg", reference_coupling_phase_deg,
            "phase of the ring-to-centre coupling [deg]", params::inRange(-360, 360));
  }
  void validate() const { params::checkFields(*this); }
};

/// A wideband, bursty in-band interferer (Wi-Fi-like).
struct RfInterfererParams {
  bool enabled = false;            ///< add the interferer
  double azimuth_deg = 90.0;       ///< direction from the array centre, robot frame [deg]
  double distance_m = 5.0;         ///< horizontal distance from the array centre [m]
  double height_m = 0.7;           ///< height above the ground [m]
  double inr_db = 10.0;            ///< interferer-to-noise ratio per sample per channel while on [dB]
  double bandwidth_hz = 0.8e6;     ///< bandwidth of the burst signal [Hz]
  double center_offset_hz = 0.0;   ///< centre of the burst spectrum relative to the LO [Hz]
  double duty_cycle = 0.3;         ///< fraction of time the interferer is on
  double burst_duration_s = 2e-3;  ///< length of one burst [s]

  template <class V>
  void visit(V& v) {
    v.field("enabled", enabled, "add a wideband bursty interferer; off by default (the paper saw none)");
    v.field("azimuth_deg", azimuth_deg, "direction of the interferer from the array centre, robot frame [deg]",
            params::inRange(-360, 360));
    v.field("distance_m", distance_m, "horizontal distance of the interferer from the array centre [m]",
            params::greaterThan(0));
    v.field("height_m", height_m, "interferer height above the ground [m]; 0.7 m = the default array plane",
            params::atLeast(0));
    v.field("inr_db", inr_db,
            "interferer-to-noise ratio per sample per channel at the reference element while a burst is on "
            "[dB]",
            params::inRange(-100, 200));
    v.field("bandwidth_hz", bandwidth_hz,
            "bandwidth of the burst (complex Gaussian noise, low-pass filtered) [Hz]; 0.8 x sample rate is "
            "Wi-Fi-like; >= sample rate = white",
            params::greaterThan(0));
    v.field("center_offset_hz", center_offset_hz, "centre of the burst spectrum relative to the LO [Hz]",
            params::inRange(-1e9, 1e9));
    v.field("duty_cycle", duty_cycle, "fraction of time a burst is on; 0.3 for a busy Wi-Fi channel",
            params::inHalfOpenRange(0, 1));
    v.field("burst_duration_s", burst_duration_s,
            "duration of one burst [s]; 2 ms is a long Wi-Fi frame; bursts repeat every duration / duty_cycle",
            params::greaterThan(0));
  }
  void validate() const { params::checkFields(*this); }
};

/// The whole RF scenario of one AoA experiment (YAML section `scenario:`).
struct RfScenarioParams {
  RfBeaconParams beacon;                  ///< the CW beacon
  RfArrayParams array;                    ///< the 8+1 array on the robot
  RfReceiverParams receiver;              ///< SDR, switching matrix, LO
  RfNoiseParams noise;                    ///< receiver noise
  RfGroundParams ground;                  ///< ground reflection
  std::vector<RfWallParams> walls;        ///< vertical walls (none by default: open space)
  bool second_order_reflections = true;   ///< add wall-ground and wall-wall double reflections
  RfScattererParams scatterers;           ///< diffuse static scatterers
  RfHardwareParams hardware;              ///< calibration residuals and coupling
  RfInterfererParams interferer;          ///< wideband bursty interferer

  template <class V>
  void visit(V& v) {
    v.field("beacon", beacon, "the CW beacon carried by the leader");
    v.field("array", array, "the 8+1 uniform circular array on the robot");
    v.field("receiver", receiver, "the two-channel SDR, the switching matrix and the LO");
    v.field("noise", noise, "receiver noise level");
    v.field("ground", ground, "the ground reflection (image source)");
    v.field("walls", walls, "vertical infinite walls (image sources); empty = open space");
    v.field("second_order_reflections", second_order_reflections,
            "add wall-ground and wall-wall double reflections (image of an image); cheap and they matter near "
            "walls");
    v.field("scatterers", scatterers, "static point scatterers (diffuse multipath), drawn per seed");
    v.field("hardware", hardware, "per-element calibration residuals and mutual coupling, drawn per seed");
    v.field("interferer", interferer, "a wideband bursty in-band interferer");
  }
  /// Field bounds (recursively), then cross-field checks: every wall farther than the ring radius,
  /// the beacon tone (tone_offset_hz + cfo_hz) and the interferer centre inside +-sample_rate/2.
  void validate() const;

  /// Carrier wavelength c / beacon.frequency_hz [m].
  double wavelengthM() const;
  /// Adjacent ring spacing array.spacing_wavelengths * wavelength [m].
  double ringSpacingM() const;
  /// Ring radius r = spacing / (2 sin(pi / N)) [m].
  double ringRadiusM() const;

  /// Free space and an ideal receiver: no ground, walls, scatterers, hardware errors, coupling,
  /// jitter, switch transient, phase noise, frequency offset or interferer; noise mode snr.
  static RfScenarioParams ideal();
};

}  // namespace leash::sim
