#pragma once
/// @file rf_simulator.h
/// Simulator of the paper's switched 8+1 AoA sensor: propagation from the beacon to every element
/// (exact spherical waves, ground and wall image sources, point scatterers), per-element hardware
/// errors and mutual coupling, and the two-channel complex baseband of one TDM cycle (tone at the
/// beacon offset plus CFO, common LO phase noise, switch jitter and transient, receiver noise, a
/// bursty wideband interferer). The model and its formulas are in datasets/sim/README.md.
///
/// Sign convention: a path of length L contributes exp(-j k L) / L (phase delay), so for a far-field
/// beacon at azimuth phi in the array plane, ch0 * conj(ch1) during the slot of ring element n has
/// the phase +k r cos(phi - gamma_n), gamma_n = 2 pi n / N: the steering vector of reference/aoa.md.
///
/// Output units: samples are scaled so that the receiver noise has E|n|^2 = 1 per sample per
/// channel; a noise-free cycle uses the same scale.

#include <complex>
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "leash/core/aoa_sensor.h"
#include "leash/core/rng.h"
#include "leash/core/time.h"
#include "leash/sim/rf_params.h"

namespace leash::sim {

/// Kind of a propagation path from the beacon to an element.
enum class RfPathKind {
  kDirect,      ///< line of sight (attenuated by the walls the beacon is behind)
  kGround,      ///< one ground reflection
  kWall,        ///< one wall reflection
  kWallGround,  ///< a wall and the ground (one image; the order follows from the geometry)
  kWallWall,    ///< two walls: first `wall` (nearest the element), then `second_wall`
  kScatterer,   ///< re-radiated by a point scatterer
};

/// One propagation path to one element. The element receives
/// `coefficient * exp(-j k length_m) / length_m` (times the common scale of the output units).
struct RfPath {
  RfPathKind kind = RfPathKind::kDirect;  ///< what the path does
  /// Index into the scenario's walls (kWall, kWallGround, kWallWall), or into RfEnvironment::reflectors
  /// when an environment is set; else -1.
  int wall = -1;
  int second_wall = -1;                   ///< second wall (or reflector) of kWallWall, else -1
  int scatterer = -1;                     ///< scatterer index (kScatterer), else -1
  double length_m = 0.0;                  ///< unfolded path length [m]
  std::complex<double> coefficient{1.0, 0.0};  ///< product of reflection / transmission / scattering factors
  /// Environment paths only (0 otherwise): how many times the path crosses an attenuating box, a
  /// static column and a body (RfEnvironment::boxes, columns, bodies); each crossing is in `coefficient`.
  int boxes_crossed = 0;
  int columns_crossed = 0;  ///< see boxes_crossed
  int bodies_crossed = 0;   ///< see boxes_crossed
};

/// A finite, one-sided planar reflector in frame A: a rectangle, e.g. one vertical face of a wall box.
/// It reflects (image source) only paths that arrive from the side `normal_A` points to and whose
/// specular point lies on the rectangle.
struct RfReflector {
  Eigen::Vector3d center_A = Eigen::Vector3d::Zero();  ///< centre of the rectangle [m]
  Eigen::Vector3d normal_A = Eigen::Vector3d::UnitX();  ///< unit normal pointing to the reflecting side
  Eigen::Vector3d axis_u_A = Eigen::Vector3d::UnitY();  ///< unit in-plane axis (orthogonal to the normal)
  Eigen::Vector3d axis_v_A = Eigen::Vector3d::UnitZ();  ///< unit in-plane axis (orthogonal to both)
  double half_u_m = 1.0;                                ///< half extent along axis_u_A [m]
  double half_v_m = 1.0;                                ///< half extent along axis_v_A [m]
  std::complex<double> reflection{-0.6, 0.0};           ///< dimensionless reflection coefficient
  /// Reflectors with the same `object` (>= 0) belong to one convex object: no double reflection
  /// between them is tried. -1 = none.
  int object = -1;
  int id = -1;  ///< world object id, for diagnostics (-1 = none)
};

/// A box with vertical z axis (yawed in frame A) that attenuates every path segment crossing its interior.
struct RfAttenuatingBox {
  Eigen::Vector3d center_A = Eigen::Vector3d::Zero();  ///< centre [m]
  Eigen::Vector3d half_size_m = Eigen::Vector3d::Ones();  ///< half extents along the box's own axes [m]
  double cos_yaw = 1.0;       ///< cos of the yaw of the box's x axis from x_A
  double sin_yaw = 0.0;       ///< sin of that yaw
  double transmission = 1.0;  ///< amplitude factor per crossing, in [0, 1]
  int id = -1;                ///< world object id (-1 = none)
};

/// A vertical cylinder (flat caps) or capsule in frame A: a person, a pillar. Paths crossing its volume
/// are multiplied by `transmission` (once per crossing segment).
struct RfColumn {
  Eigen::Vector2d p_A = Eigen::Vector2d::Zero();  ///< axis position (x_A, y_A) [m]
  double radius_m = 0.25;                         ///< [m]
  double z_min_m = -0.7;                          ///< bottom, z_A [m]
  double z_max_m = 1.05;                          ///< top, z_A [m] (a capsule's hemispheres lie inside)
  bool capsule = false;                           ///< capsule (rounded ends) instead of a flat cylinder
  double transmission = 1.0;                      ///< amplitude factor per crossing, in [0, 1]
  int id = -1;                                    ///< world object id (-1 = none)
};

/// A point scatterer in frame A (the environment's replacement of the scenario's scatterers).
struct RfScatterer {
  Eigen::Vector3d p_A = Eigen::Vector3d::Zero();  ///< position [m]
  double weight = 0.0;     ///< share of the total scattered power (the weights of one environment sum to 1)
  double phase_rad = 0.0;  ///< phase of its coefficient [rad]
};

/// A per-cycle propagation environment in frame A, replacing the scenario's infinite walls and its
/// scatterers (RfSimulator::setEnvironment). Blocking of every path by boxes, columns and bodies is
/// evaluated on the path's polyline to the array centre (the origin of A) and applied to every element
/// alike, so the shadow edge of a body does not cut the 16 cm array into lit and dark elements.
struct RfEnvironment {
  bool ground = true;                      ///< the ground reflection (also needs scenario ground.enabled)
  std::vector<RfReflector> reflectors;     ///< finite reflecting rectangles (first and second order)
  std::vector<RfAttenuatingBox> boxes;     ///< attenuate every path segment crossing them (walls)
  std::vector<RfColumn> columns;           ///< attenuate every path segment crossing them (pillars)
  std::vector<RfColumn> bodies;            ///< people: attenuate the direct path, and the others if
                                           ///< bodies_block_reflections
  bool bodies_block_reflections = true;    ///< bodies also attenuate reflected and scattered paths
  std::vector<RfScatterer> scatterers;     ///< point scatterers
  double scatterer_power_db = -15.0;       ///< their total power relative to the free-space direct path [dB]
};

/// The simulator. Construction validates the parameters and draws the per-seed quantities (hardware
/// errors and CFO from stream "rf/hardware", scatterers from "rf/scatterers", the burst pattern's
/// phase from "rf/interferer"). `simulateCycle` draws from "rf/noise", "rf/phase_noise", "rf/jitter"
/// and "rf/interferer" in call order, so a sequence of calls is reproducible bit for bit.
/// Not thread-safe (one simulator per run).
class RfSimulator {
 public:
  /// Throws ParamError (field path relative to the scenario) if `p` is invalid.
  RfSimulator(const RfScenarioParams& p, std::uint64_t seed);

  /// The seed the per-seed draws and streams were built from.
  std::uint64_t seed() const { return seed_; }
  /// The validated parameters.
  const RfScenarioParams& params() const { return params_; }
  /// The ideal geometry the estimator is told: the nominal UCA in frame A, no errors.
  const ArrayGeometry& nominalGeometry() const { return nominal_geometry_; }
  /// The geometry used for propagation: nominal plus the per-seed element position errors (frame A).
  const ArrayGeometry& trueGeometry() const { return true_geometry_; }
  /// The TDM schedule of every cycle: slot k switches in ring element (k * receiver.switch_stride) mod N,
  /// reference element N, first_slot_start 0.
  TdmSchedule schedule() const;
  /// Receiver centre (LO) frequency: beacon.frequency_hz - beacon.tone_offset_hz [Hz].
  double carrierFrequencyHz() const;
  /// Baseband frequency of the beacon tone in simulateCycle: tone_offset_hz + cfo_hz + the per-seed
  /// CFO draw [Hz] (ground truth; an estimator must find it from the reference channel).
  double toneFrequencyHz() const { return tone_hz_; }

  /// Position of a beacon at `bearing_rad` in the robot frame (CCW from +x_R), at beacon.distance_m
  /// horizontally from the array centre and beacon.height_m above the ground, expressed in frame A [m].
  Eigen::Vector3d beaconPosition(double bearing_rad) const;
  /// Bearing of that beacon in frame A, what an ideal estimator reports: wrapToPi(bearing - yaw offset).
  double trueBearingInArrayFrame(double bearing_rad) const;
  /// Converts a position in the robot frame R to frame A [m].
  Eigen::Vector3d robotToArray(const Eigen::Vector3d& p_R) const;

  /// One full noisy TDM cycle starting at time `t` with the beacon at `p_AB` (frame A, metres).
  /// Channel gains are cached for the last position. Throws std::invalid_argument if the beacon is
  /// within 1 mm of an element or of the array centre (or not finite).
  AoaCycle simulateCycle(const Eigen::Vector3d& p_AB, TimeNs t);
  /// The same cycle without receiver noise, phase noise, switch jitter, interferer or the per-seed CFO
  /// draw (tone at tone_offset_hz + cfo_hz, starting with phase 0, t_ns = 0); multipath, hardware
  /// errors, coupling and the switch transient are kept.
  AoaCycle simulateCycleNoiseFree(const Eigen::Vector3d& p_AB) const;

  /// Per-sample per-channel SNR of the free-space direct path at the reference element [dB]: snr_db in
  /// mode snr, the Friis link budget at |p_AB| in mode link_budget.
  double directPathSnrDb(const Eigen::Vector3d& p_AB) const;
  /// Complex channel gain of every element (index as in trueGeometry) for a beacon at p_AB, in output
  /// units (noise E|n|^2 = 1): sum over paths, then mutual coupling, then per-element gain/phase errors.
  /// Throws std::invalid_argument for a bad beacon position (as simulateCycle).
  std::vector<std::complex<double>> channelGains(const Eigen::Vector3d& p_AB) const;
  /// The propagation paths from a beacon at p_AB to `element` (true geometry), before coupling and
  /// hardware errors. Throws std::out_of_range for a bad element index, std::invalid_argument for a
  /// bad beacon position.
  std::vector<RfPath> propagationPaths(const Eigen::Vector3d& p_AB, int element) const;
  /// Scatterer positions drawn for this seed, frame A [m] (unused while an environment is set).
  const std::vector<Eigen::Vector3d>& scattererPositions() const { return p_AS_; }

  /// Replaces the scenario's walls and scatterers by `environment` (frame A) for the following calls
  /// (simulateCycle, channelGains, propagationPaths, simulateCycleNoiseFree) and invalidates the gain
  /// cache; the ground, hardware, noise and interferer stay as in the scenario. Throws
  /// std::invalid_argument if a reflector's axes are not unit and mutually orthogonal (1e-6), a
  /// transmission is outside [0, 1] or anything is not finite.
  void setEnvironment(const RfEnvironment& environment);
  /// Goes back to the scenario's walls and scatterers (invalidates the gain cache).
  void clearEnvironment();
  /// True while an environment is set.
  bool hasEnvironment() const { return has_environment_; }
  /// The environment set last (meaningful while hasEnvironment()).
  const RfEnvironment& environment() const { return environment_; }
  /// Position of the interferer, frame A [m].
  const Eigen::Vector3d& interfererPosition() const { return p_AI_; }
  /// True if the interferer (when enabled) is transmitting at time t.
  bool interfererActive(TimeNs t) const;

 private:
  struct Plane {
    Eigen::Vector3d n;  // unit normal pointing away from the array
    double d = 0.0;     // n . p = d on the plane; n . p < d on the array side
    std::complex<double> gamma;
    double transmission = 1.0;
    double side(const Eigen::Vector3d& p) const { return n.dot(p) - d; }
    Eigen::Vector3d mirror(const Eigen::Vector3d& p) const { return p - 2.0 * side(p) * n; }
  };

  std::vector<RfPath> pathsTo(const Eigen::Vector3d& p_AB, const Eigen::Vector3d& p_AE) const;
  // Environment mode: appends (element, path) for every path to elements [first, last).
  void environmentPaths(const Eigen::Vector3d& p_AB, int first, int last,
                        std::vector<std::pair<int, RfPath>>& out) const;
  std::vector<std::complex<double>> gainsFor(const Eigen::Vector3d& p_AB) const;
  // True if the reflection chain element -> planes[0] -> ... -> planes.back() -> beacon exists.
  static bool chainValid(const Eigen::Vector3d& p_AE, const Eigen::Vector3d& p_AB,
                         const std::vector<const Plane*>& planes);
  void checkBeaconPosition(const Eigen::Vector3d& p_AB) const;
  double outputScale(double distance_m) const;
  double drawJitter();
  // Adds carrier[n] * g(n) to out, with g(n) the switched port's gain: element sequence[k] from
  // switch_samples[k], settling exponentially from the previous element.
  void addSwitched(const std::complex<float>* carrier, const std::vector<std::complex<double>>& h,
                   const double* switch_samples, std::complex<float>* out) const;

  RfScenarioParams params_;
  std::uint64_t seed_;
  double k_ = 0.0;  // wavenumber of the beacon carrier [rad/m]
  ArrayGeometry nominal_geometry_;
  ArrayGeometry true_geometry_;
  Eigen::MatrixXcd hardware_;  // G * C, applied to the propagated element signals
  std::vector<Plane> walls_;   // frame A
  Plane ground_;
  std::vector<Eigen::Vector3d> p_AS_;                 // scatterers, frame A
  std::vector<double> scatter_weight_;                // share of the scattered power, sums to 1
  std::vector<double> scatter_phase_;                 // [rad]
  Eigen::Vector3d p_AI_ = Eigen::Vector3d::Zero();    // interferer, frame A
  std::vector<std::complex<double>> interferer_gains_;  // per element, output units
  std::vector<float> interferer_taps_;                // unit-energy low-pass FIR (empty = white)
  double burst_period_s_ = 1.0;
  double burst_phase_s_ = 0.0;
  std::vector<int> sequence_;  // ring element per slot
  double tone_hz_ = 0.0;

  Rng rng_noise_;
  Rng rng_phase_noise_;
  Rng rng_jitter_;
  Rng rng_interferer_;
  double phase_noise_rad_ = 0.0;   // LO phase at the end of the last cycle
  TimeNs last_end_ns_ = 0;
  bool started_ = false;
  double next_first_jitter_ = 0.0;  // jitter of the next cycle's first switch [samples]

  bool has_environment_ = false;
  RfEnvironment environment_;

  // Cache of the last beacon position.
  bool cache_valid_ = false;
  Eigen::Vector3d cached_p_AB_ = Eigen::Vector3d::Zero();
  std::vector<std::complex<double>> cached_gains_;

  // Scratch buffers (no allocation per cycle).
  std::vector<std::complex<float>> tone_;
  std::vector<std::complex<float>> interference_;
  std::vector<std::complex<float>> white_;
  std::vector<double> phase_;
  std::vector<double> pn_;
  std::vector<double> switch_samples_;
  std::vector<float> scratch_;
};

}  // namespace leash::sim
