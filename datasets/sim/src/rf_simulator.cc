#include "leash/sim/rf_simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "gaussian_fill.h"
#include "leash/core/angles.h"
#include "leash/core/error.h"

namespace leash::sim {
namespace {

constexpr double kBoltzmann = 1.380649e-23;  // [J/K]
constexpr int kInterfererTaps = 31;          // low-pass FIR length of the interferer's burst signal
constexpr double kMinElementDistanceM = 1e-3;

std::complex<double> polarDeg(double magnitude, double phase_deg) {
  return std::polar(magnitude, deg2rad(phase_deg));
}

double dbToAmplitude(double db) { return std::pow(10.0, db / 20.0); }

// Fraction of x in [0, 1).
double frac(double x) { return x - std::floor(x); }

// out[n] = exp(j (theta0 + omega n + pn[n])), n < count; pn may be null. The phase is formed in
// double precision and wrapped to [-pi, pi] before the (vectorised) float sin / cos.
void renderTone(double theta0, double omega, const double* pn, std::complex<float>* out, int count,
                std::vector<double>& phase, std::vector<float>& scratch) {
  phase.resize(static_cast<std::size_t>(count));
  scratch.resize(3 * static_cast<std::size_t>(count));
  Eigen::Map<Eigen::ArrayXd> th(phase.data(), count);
  th = Eigen::ArrayXd::LinSpaced(count, 0.0, static_cast<double>(count - 1)) * omega + theta0;
  if (pn != nullptr) th += Eigen::Map<const Eigen::ArrayXd>(pn, count);
  th -= kTwoPi * (th * (1.0 / kTwoPi)).round();
  Eigen::Map<Eigen::ArrayXf> thf(scratch.data(), count);
  Eigen::Map<Eigen::ArrayXf> c(scratch.data() + count, count);
  Eigen::Map<Eigen::ArrayXf> s(scratch.data() + 2 * count, count);
  thf = th.cast<float>();
  c = thf.cos();
  s = thf.sin();
  for (int n = 0; n < count; ++n) out[n] = {c[n], s[n]};
}

// Unit-energy windowed-sinc (Blackman) low-pass with two-sided bandwidth `bandwidth_fraction` of
// the sample rate; empty when the band covers the whole sample rate (white).
std::vector<float> designLowPass(double bandwidth_fraction) {
  if (bandwidth_fraction >= 1.0) return {};
  const int taps = kInterfererTaps;
  const double fc = bandwidth_fraction / 2.0;  // cutoff [cycles/sample]
  const int mid = taps / 2;
  std::vector<double> h(taps);
  double energy = 0.0;
  for (int m = 0; m < taps; ++m) {
    const double x = 2.0 * fc * (m - mid);
    const double sinc = (m == mid) ? 1.0 : std::sin(kPi * x) / (kPi * x);
    const double w = 0.42 - 0.5 * std::cos(kTwoPi * m / (taps - 1)) + 0.08 * std::cos(2.0 * kTwoPi * m / (taps - 1));
    h[m] = 2.0 * fc * sinc * w;
    energy += h[m] * h[m];
  }
  std::vector<float> out(taps);
  for (int m = 0; m < taps; ++m) out[m] = static_cast<float>(h[m] / std::sqrt(energy));
  return out;
}


// --- environment mode (RfEnvironment in frame A) ------------------------------------------------

constexpr double kFaceToleranceM = 1e-9;    // a specular point may lie this far outside its rectangle
constexpr double kMinCrossingM = 1e-6;      // shorter overlaps of a segment with a volume are touches
constexpr double kUnitTolerance = 1e-6;     // unit / orthogonal axes of a reflector

// A plane of the environment, in the convention of the static walls: side(p) = n . p - d < 0 on the
// reflecting side. `face` is the finite rectangle (null for the infinite ground).
struct EnvPlane {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  double d = 0.0;
  std::complex<double> gamma;
  const RfReflector* face = nullptr;
  double side(const Eigen::Vector3d& p) const { return n.dot(p) - d; }
  Eigen::Vector3d mirror(const Eigen::Vector3d& p) const { return p - 2.0 * side(p) * n; }
  bool onFace(const Eigen::Vector3d& x) const {
    if (face == nullptr) return true;
    const Eigen::Vector3d r = x - face->center_A;
    return std::abs(face->axis_u_A.dot(r)) <= face->half_u_m + kFaceToleranceM &&
           std::abs(face->axis_v_A.dot(r)) <= face->half_v_m + kFaceToleranceM;
  }
};

// The reflection chain x0 -> planes[0] -> ... -> planes[m-1] -> beacon (m <= 2) by the image method,
// with the validity rules of the static walls (each unfolded ray really crosses its plane, every
// specular point on the reflecting side of the chain's other planes) plus, if `check_faces`, every
// specular point on its finite rectangle. Writes the specular points and the chain's image of the beacon.
bool traceChain(const Eigen::Vector3d& x0, const Eigen::Vector3d& p_AB, const EnvPlane* const* planes, int m,
                bool check_faces, Eigen::Vector3d* points, Eigen::Vector3d* image) {
  Eigen::Vector3d images[3];
  images[m] = p_AB;
  for (int i = m - 1; i >= 0; --i) images[i] = planes[i]->mirror(images[i + 1]);
  Eigen::Vector3d x = x0;
  for (int i = 0; i < m; ++i) {
    const double s_x = planes[i]->side(x), s_t = planes[i]->side(images[i]);
    if (!(s_x < 0.0 && s_t > 0.0)) return false;
    x = x + (s_x / (s_x - s_t)) * (images[i] - x);
    if (check_faces && !planes[i]->onFace(x)) return false;
    for (int j = 0; j < m; ++j)
      if (j != i && planes[j]->side(x) > 1e-9) return false;
    points[i] = x;
  }
  *image = images[0];
  return true;
}

// True if the segment a-b runs through the interior of the box for more than kMinCrossingM.
bool segmentCrossesBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const RfAttenuatingBox& box) {
  const double c = box.cos_yaw, s = box.sin_yaw;
  auto toBox = [c, s, &box](const Eigen::Vector3d& p) {
    const Eigen::Vector3d r = p - box.center_A;
    return Eigen::Vector3d(c * r.x() + s * r.y(), -s * r.x() + c * r.y(), r.z());
  };
  const Eigen::Vector3d pa = toBox(a);
  const Eigen::Vector3d dir = toBox(b) - pa;
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double h = box.half_size_m[k];
    if (std::abs(dir[k]) < 1e-15) {
      if (std::abs(pa[k]) >= h) return false;
      continue;
    }
    double ta = (-h - pa[k]) / dir[k], tb = (h - pa[k]) / dir[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 >= t1) return false;
  }
  return (t1 - t0) * dir.norm() > kMinCrossingM;
}

// Squared distance between the segments p1-q1 and p2-q2 (closest points by clamped parameters).
double segmentSegmentDistanceSq(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2,
                                const Eigen::Vector3d& q2) {
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  constexpr double kTiny = 1e-18;
  if (a <= kTiny && e <= kTiny) return r.squaredNorm();
  if (a <= kTiny) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kTiny) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > kTiny * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + s * d1) - (p2 + t * d2)).squaredNorm();
}

// True if the segment a-b runs through the column's volume (for more than kMinCrossingM for a cylinder;
// closer to a capsule's axis than its radius).
bool segmentCrossesColumn(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const RfColumn& col) {
  const double r = col.radius_m;
  if (col.capsule) {
    const double lo = std::min(col.z_min_m + r, col.z_max_m - r), hi = std::max(col.z_min_m + r, col.z_max_m - r);
    const Eigen::Vector3d axis_lo(col.p_A.x(), col.p_A.y(), lo), axis_hi(col.p_A.x(), col.p_A.y(), hi);
    return segmentSegmentDistanceSq(a, b, axis_lo, axis_hi) < r * r * (1.0 - 1e-12);
  }
  const Eigen::Vector2d ax = a.head<2>() - col.p_A, dx = (b - a).head<2>();
  double t0 = 0.0, t1 = 1.0;
  const double qa = dx.squaredNorm(), qb = 2.0 * ax.dot(dx), qc = ax.squaredNorm() - r * r;
  if (qa < 1e-18) {
    if (qc >= 0.0) return false;
  } else {
    const double disc = qb * qb - 4.0 * qa * qc;
    if (disc <= 0.0) return false;
    const double sq = std::sqrt(disc);
    t0 = std::max(t0, (-qb - sq) / (2.0 * qa));
    t1 = std::min(t1, (-qb + sq) / (2.0 * qa));
    if (t0 >= t1) return false;
  }
  const double dz = b.z() - a.z();
  if (std::abs(dz) < 1e-15) {
    if (a.z() <= col.z_min_m || a.z() >= col.z_max_m) return false;
  } else {
    double ta = (col.z_min_m - a.z()) / dz, tb = (col.z_max_m - a.z()) / dz;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 >= t1) return false;
  }
  return (t1 - t0) * (b - a).norm() > kMinCrossingM;
}

// True if p lies in the closed box (grown by kFaceToleranceM).
bool pointInBox(const Eigen::Vector3d& p, const RfAttenuatingBox& box) {
  const Eigen::Vector3d r = p - box.center_A;
  const double x = box.cos_yaw * r.x() + box.sin_yaw * r.y(), y = -box.sin_yaw * r.x() + box.cos_yaw * r.y();
  const Eigen::Vector3d& h = box.half_size_m;
  return std::abs(x) <= h.x() + kFaceToleranceM && std::abs(y) <= h.y() + kFaceToleranceM &&
         std::abs(r.z()) <= h.z() + kFaceToleranceM;
}

// True if p lies in the closed column (grown by kFaceToleranceM).
bool pointInColumn(const Eigen::Vector3d& p, const RfColumn& col) {
  const double rho = (p.head<2>() - col.p_A).norm(), r = col.radius_m + kFaceToleranceM;
  if (!col.capsule) return rho <= r && p.z() >= col.z_min_m - kFaceToleranceM && p.z() <= col.z_max_m + kFaceToleranceM;
  const double lo = std::min(col.z_min_m + col.radius_m, col.z_max_m - col.radius_m);
  const double hi = std::max(col.z_min_m + col.radius_m, col.z_max_m - col.radius_m);
  return std::hypot(rho, p.z() - std::clamp(p.z(), lo, hi)) <= r;
}

// Attenuation of one path: the product of the transmissions crossed, and the crossings by kind.
struct PathLoss {
  double factor = 1.0;
  int boxes = 0;
  int columns = 0;
  int bodies = 0;
};

bool isUnit(const Eigen::Vector3d& v) { return std::abs(v.norm() - 1.0) <= kUnitTolerance; }

}  // namespace

RfSimulator::RfSimulator(const RfScenarioParams& p, std::uint64_t seed)
    : params_(p),
      seed_(seed),
      rng_noise_(seed, "rf/noise"),
      rng_phase_noise_(seed, "rf/phase_noise"),
      rng_jitter_(seed, "rf/jitter"),
      rng_interferer_(seed, "rf/interferer") {
  params_.validate();
  const int n_ring = params_.array.ring_elements;
  for (int k = 0; k < n_ring; ++k)
    sequence_.push_back(static_cast<int>((static_cast<std::int64_t>(k) * params_.receiver.switch_stride) % n_ring));
  const int n_el = n_ring + 1;
  k_ = kTwoPi / params_.wavelengthM();
  nominal_geometry_ = ArrayGeometry::uniformCircular(n_ring, params_.ringRadiusM());

  // Per-seed hardware: every draw is made whatever the std, so a std only scales its own draws.
  const RfHardwareParams& hw = params_.hardware;
  const Rng hw_rng(seed, "rf/hardware");
  Rng gain_rng = hw_rng.child("gain"), phase_rng = hw_rng.child("phase"), pos_rng = hw_rng.child("position"),
      cfo_rng = hw_rng.child("cfo");
  true_geometry_ = nominal_geometry_;
  Eigen::MatrixXcd gain = Eigen::MatrixXcd::Zero(n_el, n_el);
  for (int e = 0; e < n_el; ++e) {
    Eigen::Vector3d err;
    for (int i = 0; i < 3; ++i) err[i] = hw.position_error_std_m * pos_rng.normal();
    true_geometry_.p_AE[e] += err;
    const double g_db = hw.gain_error_std_db * gain_rng.normal();
    const double ph_deg = hw.phase_error_std_deg * phase_rng.normal();
    gain(e, e) = polarDeg(dbToAmplitude(g_db), ph_deg);
  }
  Eigen::MatrixXcd coupling = Eigen::MatrixXcd::Identity(n_el, n_el);
  const std::complex<double> c_ring =
      hw.coupling_db <= kRfCouplingOffDb ? 0.0 : polarDeg(dbToAmplitude(hw.coupling_db), hw.coupling_phase_deg);
  const std::complex<double> c_ref = hw.reference_coupling_db <= kRfCouplingOffDb
                                         ? 0.0
                                         : polarDeg(dbToAmplitude(hw.reference_coupling_db),
                                                    hw.reference_coupling_phase_deg);
  for (int e = 0; e < n_ring; ++e) {
    coupling(e, (e + 1) % n_ring) += c_ring;
    coupling(e, (e + n_ring - 1) % n_ring) += c_ring;
    coupling(e, n_ring) += c_ref;
    coupling(n_ring, e) += c_ref;
  }
  hardware_ = gain * coupling;
  tone_hz_ = params_.beacon.tone_offset_hz + params_.receiver.cfo_hz + params_.receiver.cfo_std_hz * cfo_rng.normal();
  const double nyquist = params_.receiver.sample_rate_hz / 2.0;
  if (!(std::abs(tone_hz_) < nyquist))
    throw ParamError("receiver.cfo_std_hz", "the drawn frequency offset puts the tone at " +
                                                params::formatNumber(tone_hz_) +
                                                " Hz, outside +-sample_rate_hz / 2; reduce cfo_std_hz");

  // Reflecting planes in frame A (rotation about z only: horizontal distances are unchanged).
  const double yaw = deg2rad(params_.array.yaw_offset_deg);
  for (const RfWallParams& w : params_.walls) {
    Plane pl;
    const double a = deg2rad(w.azimuth_deg) - yaw;
    pl.n = Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
    pl.d = w.distance_m;
    pl.gamma = polarDeg(w.reflection_magnitude, w.reflection_phase_deg);
    pl.transmission = dbToAmplitude(-w.transmission_loss_db);
    walls_.push_back(pl);
  }
  ground_.n = Eigen::Vector3d(0.0, 0.0, -1.0);
  ground_.d = params_.array.height_m;
  ground_.gamma = polarDeg(params_.ground.reflection_magnitude, params_.ground.reflection_phase_deg);

  // Scatterers: uniform in the annulus (by area) and in height; Rayleigh amplitudes, uniform phases.
  const RfScattererParams& sp = params_.scatterers;
  Rng sc_rng(seed, "rf/scatterers");
  double weight_sum = 0.0;
  for (int i = 0; i < sp.count; ++i) {
    const double rho = std::sqrt(sc_rng.uniform(sp.min_distance_m * sp.min_distance_m,
                                                sp.max_distance_m * sp.max_distance_m));
    const double az = sc_rng.uniform(0.0, kTwoPi);
    const double h = sc_rng.uniform(sp.min_height_m, sp.max_height_m);
    p_AS_.push_back(robotToArray(Eigen::Vector3d(rho * std::cos(az), rho * std::sin(az), h)));
    const double w = std::norm(sc_rng.complexNormal(1.0));
    scatter_weight_.push_back(w);
    scatter_phase_.push_back(sc_rng.uniform(-kPi, kPi));
    weight_sum += w;
  }
  for (double& w : scatter_weight_) w = weight_sum > 0 ? w / weight_sum : 0.0;

  // Interferer: direct path only, through the same antennas (coupling and hardware errors).
  const RfInterfererParams& ip = params_.interferer;
  const double ia = deg2rad(ip.azimuth_deg);
  p_AI_ = robotToArray(Eigen::Vector3d(ip.distance_m * std::cos(ia), ip.distance_m * std::sin(ia), ip.height_m));
  Eigen::VectorXcd u(n_el);
  for (int e = 0; e < n_el; ++e) {
    const double len = (true_geometry_.p_AE[e] - p_AI_).norm();
    if (ip.enabled && len < kMinElementDistanceM)
      throw ParamError("interferer.distance_m", "the interferer is within 1 mm of element " + std::to_string(e));
    u[e] = std::polar(1.0 / std::max(len, kMinElementDistanceM), -k_ * len);
  }
  const Eigen::VectorXcd hi = hardware_ * u * (std::sqrt(std::pow(10.0, ip.inr_db / 10.0)) * p_AI_.norm());
  interferer_gains_.assign(hi.data(), hi.data() + n_el);
  interferer_taps_ = designLowPass(ip.bandwidth_hz / params_.receiver.sample_rate_hz);
  burst_period_s_ = ip.burst_duration_s / ip.duty_cycle;
  Rng pattern_rng = Rng(seed, "rf/interferer").child("pattern");
  burst_phase_s_ = pattern_rng.uniform(0.0, burst_period_s_);
}

TdmSchedule RfSimulator::schedule() const {
  TdmSchedule s;
  s.slot_samples = params_.receiver.slot_samples;
  s.settle_samples = params_.receiver.settle_samples;
  s.sequence = sequence_;
  s.reference_element = params_.array.ring_elements;
  s.first_slot_start = 0;
  return s;
}

double RfSimulator::carrierFrequencyHz() const {
  return params_.beacon.frequency_hz - params_.beacon.tone_offset_hz;
}

Eigen::Vector3d RfSimulator::robotToArray(const Eigen::Vector3d& p_R) const {
  const Eigen::Vector3d raised = p_R - Eigen::Vector3d(0.0, 0.0, params_.array.height_m);
  return Eigen::AngleAxisd(-deg2rad(params_.array.yaw_offset_deg), Eigen::Vector3d::UnitZ()) * raised;
}

Eigen::Vector3d RfSimulator::beaconPosition(double bearing_rad) const {
  const double d = params_.beacon.distance_m;
  return robotToArray(Eigen::Vector3d(d * std::cos(bearing_rad), d * std::sin(bearing_rad), params_.beacon.height_m));
}

double RfSimulator::trueBearingInArrayFrame(double bearing_rad) const {
  return wrapToPi(bearing_rad - deg2rad(params_.array.yaw_offset_deg));
}

bool RfSimulator::interfererActive(TimeNs t) const {
  if (!params_.interferer.enabled) return false;
  const double u = frac((nsToSeconds(t) - burst_phase_s_) / burst_period_s_);
  return u < params_.interferer.duty_cycle;
}

double RfSimulator::directPathSnrDb(const Eigen::Vector3d& p_AB) const {
  const RfNoiseParams& np = params_.noise;
  if (np.mode == RfNoiseMode::kSnr) return np.snr_db;
  const double d = p_AB.norm();
  const double fspl_db = 20.0 * std::log10(4.0 * kPi * d / params_.wavelengthM());
  const double rx_dbm = params_.beacon.tx_power_dbm + params_.beacon.antenna_gain_dbi + params_.array.antenna_gain_dbi -
                        fspl_db - np.cable_loss_db;
  const double noise_dbm =
      10.0 * std::log10(kBoltzmann * np.temperature_k * params_.receiver.sample_rate_hz) + 30.0 + np.noise_figure_db;
  return rx_dbm - noise_dbm;
}

double RfSimulator::outputScale(double distance_m) const {
  // The direct path at the array centre has amplitude scale / distance = sqrt(SNR).
  const double snr_db = directPathSnrDb(Eigen::Vector3d(distance_m, 0.0, 0.0));
  return std::sqrt(std::pow(10.0, snr_db / 10.0)) * distance_m;
}

void RfSimulator::checkBeaconPosition(const Eigen::Vector3d& p_AB) const {
  if (!p_AB.allFinite()) throw std::invalid_argument("RfSimulator: beacon position is not finite");
  for (std::size_t e = 0; e < true_geometry_.p_AE.size(); ++e)
    if ((true_geometry_.p_AE[e] - p_AB).norm() < kMinElementDistanceM)
      throw std::invalid_argument("RfSimulator: beacon position is within 1 mm of element " + std::to_string(e));
  if (p_AB.norm() < kMinElementDistanceM)
    throw std::invalid_argument("RfSimulator: beacon position is within 1 mm of the array centre");
}

bool RfSimulator::chainValid(const Eigen::Vector3d& p_AE, const Eigen::Vector3d& p_AB,
                             const std::vector<const Plane*>& planes) {
  const int m = static_cast<int>(planes.size());
  // images[i]: the beacon mirrored in planes[m-1], ..., planes[i] (images[m] = the beacon).
  std::vector<Eigen::Vector3d> images(m + 1);
  images[m] = p_AB;
  for (int i = m - 1; i >= 0; --i) images[i] = planes[i]->mirror(images[i + 1]);
  Eigen::Vector3d x = p_AE;
  for (int i = 0; i < m; ++i) {
    const double s_x = planes[i]->side(x), s_t = planes[i]->side(images[i]);
    if (!(s_x < 0.0 && s_t > 0.0)) return false;
    x = x + (s_x / (s_x - s_t)) * (images[i] - x);
    for (int j = 0; j < m; ++j)
      if (j != i && planes[j]->side(x) > 1e-9) return false;
  }
  return true;
}

std::vector<RfPath> RfSimulator::pathsTo(const Eigen::Vector3d& p_AB, const Eigen::Vector3d& p_AE) const {
  std::vector<RfPath> paths;
  const int n_walls = static_cast<int>(walls_.size());
  std::vector<bool> behind(n_walls);
  double through = 1.0;  // every beacon path crosses each wall the beacon is behind exactly once
  for (int w = 0; w < n_walls; ++w) {
    behind[w] = walls_[w].side(p_AB) > 0.0;
    if (behind[w]) through *= walls_[w].transmission;
  }
  auto add = [&](RfPathKind kind, const Eigen::Vector3d& image, std::complex<double> coef, int w1 = -1, int w2 = -1) {
    RfPath p;
    p.kind = kind;
    p.wall = w1;
    p.second_wall = w2;
    p.length_m = (p_AE - image).norm();
    p.coefficient = coef * through;
    paths.push_back(p);
  };
  add(RfPathKind::kDirect, p_AB, 1.0);
  const bool ground = params_.ground.enabled && ground_.side(p_AB) < 0.0;
  if (ground && chainValid(p_AE, p_AB, {&ground_})) add(RfPathKind::kGround, ground_.mirror(p_AB), ground_.gamma);
  for (int w = 0; w < n_walls; ++w) {
    if (behind[w]) continue;
    const Plane& pw = walls_[w];
    if (chainValid(p_AE, p_AB, {&pw})) add(RfPathKind::kWall, pw.mirror(p_AB), pw.gamma, w);
    if (!params_.second_order_reflections) continue;
    if (ground && (chainValid(p_AE, p_AB, {&pw, &ground_}) || chainValid(p_AE, p_AB, {&ground_, &pw})))
      add(RfPathKind::kWallGround, ground_.mirror(pw.mirror(p_AB)), pw.gamma * ground_.gamma, w);
    for (int w2 = 0; w2 < n_walls; ++w2) {
      if (w2 == w || behind[w2]) continue;
      const Plane& pw2 = walls_[w2];
      if (chainValid(p_AE, p_AB, {&pw, &pw2}))
        add(RfPathKind::kWallWall, pw.mirror(pw2.mirror(p_AB)), pw.gamma * pw2.gamma, w, w2);
    }
  }
  // Scatterers: amplitudes normalised so their incoherent power sum at the array centre is power_db
  // below the free-space direct path; each wall crossing on either leg costs its transmission loss.
  const double scatter_power = std::pow(10.0, params_.scatterers.power_db / 10.0);
  const double d_ref = p_AB.norm();
  for (std::size_t s = 0; s < p_AS_.size(); ++s) {
    const Eigen::Vector3d& p_s = p_AS_[s];
    double loss = 1.0;
    for (int w = 0; w < n_walls; ++w) {
      const bool s_behind = walls_[w].side(p_s) > 0.0;
      if (s_behind != behind[w]) loss *= walls_[w].transmission;  // beacon -> scatterer
      if (s_behind) loss *= walls_[w].transmission;               // scatterer -> element
    }
    const double leg1 = (p_AB - p_s).norm();
    const double len_ref = leg1 + p_s.norm();
    RfPath p;
    p.kind = RfPathKind::kScatterer;
    p.scatterer = static_cast<int>(s);
    p.length_m = leg1 + (p_s - p_AE).norm();
    p.coefficient = std::polar(std::sqrt(scatter_power * scatter_weight_[s]) * len_ref / d_ref * loss, scatter_phase_[s]);
    paths.push_back(p);
  }
  return paths;
}

std::vector<RfPath> RfSimulator::propagationPaths(const Eigen::Vector3d& p_AB, int element) const {
  if (element < 0 || element >= static_cast<int>(true_geometry_.p_AE.size()))
    throw std::out_of_range("RfSimulator::propagationPaths: element " + std::to_string(element) + " out of range");
  checkBeaconPosition(p_AB);
  if (has_environment_) {
    std::vector<std::pair<int, RfPath>> tagged;
    environmentPaths(p_AB, element, element + 1, tagged);
    std::vector<RfPath> paths;
    paths.reserve(tagged.size());
    for (const auto& [e, path] : tagged) paths.push_back(path);
    return paths;
  }
  return pathsTo(p_AB, true_geometry_.p_AE[element]);
}

std::vector<std::complex<double>> RfSimulator::gainsFor(const Eigen::Vector3d& p_AB) const {
  const int n_el = static_cast<int>(true_geometry_.p_AE.size());
  if (has_environment_) {
    std::vector<std::pair<int, RfPath>> paths;
    environmentPaths(p_AB, 0, n_el, paths);
    Eigen::VectorXcd u = Eigen::VectorXcd::Zero(n_el);
    for (const auto& [e, p] : paths) u[e] += p.coefficient * std::polar(1.0 / p.length_m, -k_ * p.length_m);
    const Eigen::VectorXcd h = hardware_ * u * outputScale(p_AB.norm());
    return {h.data(), h.data() + n_el};
  }
  Eigen::VectorXcd u(n_el);
  for (int e = 0; e < n_el; ++e) {
    std::complex<double> sum = 0.0;
    for (const RfPath& p : pathsTo(p_AB, true_geometry_.p_AE[e]))
      sum += p.coefficient * std::polar(1.0 / p.length_m, -k_ * p.length_m);
    u[e] = sum;
  }
  const Eigen::VectorXcd h = hardware_ * u * outputScale(p_AB.norm());
  return {h.data(), h.data() + n_el};
}

std::vector<std::complex<double>> RfSimulator::channelGains(const Eigen::Vector3d& p_AB) const {
  checkBeaconPosition(p_AB);
  return gainsFor(p_AB);
}

void RfSimulator::setEnvironment(const RfEnvironment& environment) {
  const std::string who = "RfSimulator::setEnvironment: ";
  auto fail = [&who](const std::string& what, std::size_t i, const std::string& why) {
    throw std::invalid_argument(who + what + " " + std::to_string(i) + ": " + why);
  };
  auto checkTransmission = [&fail](const std::string& what, std::size_t i, double t) {
    if (!(t >= 0.0 && t <= 1.0)) fail(what, i, "expected a transmission in [0, 1], got " + params::formatNumber(t));
  };
  for (std::size_t i = 0; i < environment.reflectors.size(); ++i) {
    const RfReflector& r = environment.reflectors[i];
    if (!r.center_A.allFinite() || !std::isfinite(r.half_u_m) || !std::isfinite(r.half_v_m) ||
        !std::isfinite(r.reflection.real()) || !std::isfinite(r.reflection.imag()))
      fail("reflector", i, "not finite");
    if (!isUnit(r.normal_A) || !isUnit(r.axis_u_A) || !isUnit(r.axis_v_A) ||
        std::abs(r.normal_A.dot(r.axis_u_A)) > kUnitTolerance || std::abs(r.normal_A.dot(r.axis_v_A)) > kUnitTolerance ||
        std::abs(r.axis_u_A.dot(r.axis_v_A)) > kUnitTolerance)
      fail("reflector", i, "normal and axes must be unit vectors, mutually orthogonal");
    if (!(r.half_u_m >= 0.0 && r.half_v_m >= 0.0)) fail("reflector", i, "half extents must be >= 0");
  }
  for (std::size_t i = 0; i < environment.boxes.size(); ++i) {
    const RfAttenuatingBox& b = environment.boxes[i];
    if (!b.center_A.allFinite() || !b.half_size_m.allFinite() || !std::isfinite(b.cos_yaw) || !std::isfinite(b.sin_yaw))
      fail("box", i, "not finite");
    checkTransmission("box", i, b.transmission);
  }
  auto checkColumns = [&](const std::vector<RfColumn>& cols, const std::string& what) {
    for (std::size_t i = 0; i < cols.size(); ++i) {
      const RfColumn& c = cols[i];
      if (!c.p_A.allFinite() || !std::isfinite(c.z_min_m) || !std::isfinite(c.z_max_m)) fail(what, i, "not finite");
      if (!(c.radius_m > 0.0)) fail(what, i, "expected radius_m > 0, got " + params::formatNumber(c.radius_m));
      if (!(c.z_min_m <= c.z_max_m)) fail(what, i, "expected z_min_m <= z_max_m");
      checkTransmission(what, i, c.transmission);
    }
  };
  checkColumns(environment.columns, "column");
  checkColumns(environment.bodies, "body");
  for (std::size_t i = 0; i < environment.scatterers.size(); ++i) {
    const RfScatterer& sc = environment.scatterers[i];
    if (!sc.p_A.allFinite() || !std::isfinite(sc.weight) || !std::isfinite(sc.phase_rad) || sc.weight < 0.0)
      fail("scatterer", i, "expected a finite position, phase and weight >= 0");
  }
  if (!std::isfinite(environment.scatterer_power_db))
    throw std::invalid_argument(who + "scatterer_power_db is not finite");
  environment_ = environment;
  has_environment_ = true;
  cache_valid_ = false;
}

void RfSimulator::clearEnvironment() {
  has_environment_ = false;
  cache_valid_ = false;
}

void RfSimulator::environmentPaths(const Eigen::Vector3d& p_AB, int first, int last,
                                   std::vector<std::pair<int, RfPath>>& out) const {
  const RfEnvironment& env = environment_;
  const std::vector<Eigen::Vector3d>& p_AE = true_geometry_.p_AE;
  const int n_refl = static_cast<int>(env.reflectors.size());
  std::vector<EnvPlane> planes(static_cast<std::size_t>(n_refl));
  double r_max = 0.0;  // every element lies within r_max of the array centre
  for (int e = first; e < last; ++e) r_max = std::max(r_max, p_AE[e].norm());
  std::vector<char> element_front(static_cast<std::size_t>(n_refl)), beacon_front(static_cast<std::size_t>(n_refl));
  for (int i = 0; i < n_refl; ++i) {
    const RfReflector& r = env.reflectors[i];
    EnvPlane& pl = planes[i];
    pl.n = -r.normal_A;
    pl.d = pl.n.dot(r.center_A);
    pl.gamma = r.reflection;
    pl.face = &r;
    element_front[i] = pl.d > -r_max;  // side(centre) = -d < r_max: some element may be in front
    beacon_front[i] = pl.side(p_AB) < 0.0;
  }
  EnvPlane ground;
  ground.n = ground_.n;
  ground.d = ground_.d;
  ground.gamma = ground_.gamma;
  const bool has_ground = env.ground && params_.ground.enabled && ground.side(p_AB) < 0.0;

  // Each segment of a path crossing an object costs its transmission once, except a segment that
  // continues a passage: the previous segment crossed the same object and ended inside it (e.g. a
  // ground reflection point under a wall or a person), so the pair counts once.
  auto polylineLoss = [&env](const Eigen::Vector3d* pts, int n, bool direct) {
    PathLoss loss;
    auto passages = [pts, n](auto crosses, auto inside) {
      int count = 0;
      bool previous = false;
      for (int i = 0; i + 1 < n; ++i) {
        const bool crossed = crosses(pts[i], pts[i + 1]);
        if (crossed && !(previous && inside(pts[i]))) ++count;
        previous = crossed;
      }
      return count;
    };
    for (const RfAttenuatingBox& box : env.boxes) {
      const int k = passages([&box](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return segmentCrossesBox(a, b, box); },
                             [&box](const Eigen::Vector3d& a) { return pointInBox(a, box); });
      for (int i = 0; i < k; ++i) loss.factor *= box.transmission;
      loss.boxes += k;
    }
    auto columnPassages = [&passages](const RfColumn& col) {
      return passages([&col](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return segmentCrossesColumn(a, b, col); },
                      [&col](const Eigen::Vector3d& a) { return pointInColumn(a, col); });
    };
    for (const RfColumn& col : env.columns) {
      const int k = columnPassages(col);
      for (int i = 0; i < k; ++i) loss.factor *= col.transmission;
      loss.columns += k;
    }
    if (direct || env.bodies_block_reflections)
      for (const RfColumn& body : env.bodies) {
        const int k = columnPassages(body);
        for (int i = 0; i < k; ++i) loss.factor *= body.transmission;
        loss.bodies += k;
      }
    return loss;
  };
  auto emit = [&out](int e, RfPathKind kind, double length, std::complex<double> coef, const PathLoss& loss, int w1,
                     int w2, int sc) {
    RfPath p;
    p.kind = kind;
    p.wall = w1;
    p.second_wall = w2;
    p.scatterer = sc;
    p.length_m = length;
    p.coefficient = coef * loss.factor;
    p.boxes_crossed = loss.boxes;
    p.columns_crossed = loss.columns;
    p.bodies_crossed = loss.bodies;
    out.emplace_back(e, p);
  };
  const Eigen::Vector3d centre = Eigen::Vector3d::Zero();

  // Direct path: blocking on the segment centre - beacon.
  {
    const Eigen::Vector3d pts[2] = {centre, p_AB};
    const PathLoss loss = polylineLoss(pts, 2, true);
    for (int e = first; e < last; ++e) emit(e, RfPathKind::kDirect, (p_AE[e] - p_AB).norm(), 1.0, loss, -1, -1, -1);
  }
  // A reflection chain (optionally with a second ordering of the same planes, as for wall-ground):
  // geometry per element, blocking once on the centre's polyline (the first valid element's if the
  // unfolded ray from the centre misses a plane).
  auto chain = [&](RfPathKind kind, const EnvPlane* const* planes_a, const EnvPlane* const* planes_b, int m,
                   std::complex<double> coef, int w1, int w2) {
    PathLoss loss;
    bool loss_known = false;
    for (int e = first; e < last; ++e) {
      Eigen::Vector3d pts[4], image;
      const EnvPlane* const* used = planes_a;
      bool ok = traceChain(p_AE[e], p_AB, planes_a, m, true, pts + 1, &image);
      if (!ok && planes_b != nullptr) {
        used = planes_b;
        ok = traceChain(p_AE[e], p_AB, planes_b, m, true, pts + 1, &image);
      }
      if (!ok) continue;
      if (!loss_known) {
        Eigen::Vector3d centre_pts[4], centre_image;
        if (traceChain(centre, p_AB, used, m, false, centre_pts + 1, &centre_image)) {
          centre_pts[0] = centre;
          centre_pts[m + 1] = p_AB;
          loss = polylineLoss(centre_pts, m + 2, false);
        } else {
          pts[0] = p_AE[e];
          pts[m + 1] = p_AB;
          loss = polylineLoss(pts, m + 2, false);
        }
        loss_known = true;
      }
      emit(e, kind, (p_AE[e] - image).norm(), coef, loss, w1, w2, -1);
    }
  };
  if (has_ground) {
    const EnvPlane* g[1] = {&ground};
    chain(RfPathKind::kGround, g, nullptr, 1, ground.gamma, -1, -1);
  }
  const bool second = params_.second_order_reflections;
  // As with the scenario's walls, a reflector the beacon is behind takes part in no reflection (the
  // beacon's paths through its object are attenuated instead).
  for (int i = 0; i < n_refl; ++i) {
    if (!beacon_front[i]) continue;
    const EnvPlane* pi = &planes[i];
    if (element_front[i]) {
      const EnvPlane* c1[1] = {pi};
      chain(RfPathKind::kWall, c1, nullptr, 1, pi->gamma, i, -1);
    }
    if (!second) continue;
    if (has_ground) {
      const EnvPlane* wg[2] = {pi, &ground};
      const EnvPlane* gw[2] = {&ground, pi};
      chain(RfPathKind::kWallGround, wg, gw, 2, pi->gamma * ground.gamma, i, -1);
    }
    if (!element_front[i]) continue;
    const int object = env.reflectors[i].object;
    for (int j = 0; j < n_refl; ++j) {
      if (j == i || !beacon_front[j] || (object >= 0 && env.reflectors[j].object == object)) continue;
      const EnvPlane* ww[2] = {pi, &planes[j]};
      chain(RfPathKind::kWallWall, ww, nullptr, 2, pi->gamma * planes[j].gamma, i, j);
    }
  }
  // Scatterers: the normalisation of the scenario's scatterers (their power sum at the array centre is
  // scatterer_power_db below the free-space direct path), times the blocking of both legs.
  const double scatter_power = std::pow(10.0, env.scatterer_power_db / 10.0);
  const double d_ref = p_AB.norm();
  for (std::size_t s = 0; s < env.scatterers.size(); ++s) {
    const RfScatterer& sc = env.scatterers[s];
    const Eigen::Vector3d pts[3] = {centre, sc.p_A, p_AB};
    const PathLoss loss = polylineLoss(pts, 3, false);
    const double leg1 = (p_AB - sc.p_A).norm();
    const double len_ref = leg1 + sc.p_A.norm();
    const std::complex<double> coef = std::polar(std::sqrt(scatter_power * sc.weight) * len_ref / d_ref, sc.phase_rad);
    for (int e = first; e < last; ++e)
      emit(e, RfPathKind::kScatterer, leg1 + (sc.p_A - p_AE[e]).norm(), coef, loss, -1, -1, static_cast<int>(s));
  }
}

double RfSimulator::drawJitter() {
  const double sd = params_.receiver.switch_jitter_std_samples;
  if (!(sd > 0.0)) return 0.0;
  return std::clamp(sd * rng_jitter_.normal(), -4.0 * sd, 4.0 * sd);
}

void RfSimulator::addSwitched(const std::complex<float>* carrier, const std::vector<std::complex<double>>& h,
                              const double* switch_samples, std::complex<float>* out) const {
  const int slots = params_.array.ring_elements;  // slot k carries element sequence_[k]
  const int total = params_.receiver.slot_samples * slots;
  const double tau = params_.receiver.switch_transient_samples;
  auto clampIndex = [total](double x) { return static_cast<int>(std::clamp(std::ceil(x), 0.0, double(total))); };
  // Before the first switch the port is still on the previous cycle's last element (settled).
  int n = 0;
  const int first = clampIndex(switch_samples[0]);
  const std::complex<float> g_last(h[sequence_[slots - 1]]);
  for (; n < first; ++n) out[n] += carrier[n] * g_last;
  for (int k = 0; k < slots; ++k) {
    const int end = clampIndex(switch_samples[k + 1]);
    const std::complex<double> h_new = h[sequence_[k]], h_old = h[sequence_[(k + slots - 1) % slots]];
    if (tau > 0.0) {
      const int transient_end = std::min(end, clampIndex(switch_samples[k] + 40.0 * tau));
      for (; n < transient_end; ++n) {
        const double w = std::exp(-(n - switch_samples[k]) / tau);
        out[n] += carrier[n] * std::complex<float>(h_new + (h_old - h_new) * w);
      }
    }
    const std::complex<float> g(h_new);
    for (; n < end; ++n) out[n] += carrier[n] * g;
  }
}

AoaCycle RfSimulator::simulateCycle(const Eigen::Vector3d& p_AB, TimeNs t) {
  if (!cache_valid_ || !(p_AB == cached_p_AB_)) {
    checkBeaconPosition(p_AB);
    cached_gains_ = gainsFor(p_AB);
    cached_p_AB_ = p_AB;
    cache_valid_ = true;
  }
  const RfReceiverParams& rx = params_.receiver;
  const int slots = params_.array.ring_elements;
  const int total = rx.slot_samples * slots;
  const int ref = slots;
  const double fs = rx.sample_rate_hz;

  AoaCycle c;
  c.t_ns = t;
  c.sample_rate_hz = fs;
  c.center_frequency_hz = carrierFrequencyHz();
  c.ch0.resize(total);
  c.ch1.resize(total);

  // Receiver noise first (E|n|^2 = 1), then the signals are added on top.
  const float noise_sd = static_cast<float>(std::sqrt(0.5));
  internal::fillComplexGaussian(rng_noise_, noise_sd, c.ch0.data(), total, scratch_);
  internal::fillComplexGaussian(rng_noise_, noise_sd, c.ch1.data(), total, scratch_);

  // Common LO phase noise (Wiener), continued across calls; a gap between cycles diffuses too.
  const double lw = rx.phase_noise_linewidth_hz;
  if (!started_) {
    started_ = true;
    last_end_ns_ = t;
    next_first_jitter_ = drawJitter();
  }
  std::vector<double>& pn = pn_;
  const double* pn_ptr = nullptr;
  if (lw > 0.0) {
    if (t > last_end_ns_) phase_noise_rad_ += std::sqrt(kTwoPi * lw * nsToSeconds(t - last_end_ns_)) * rng_phase_noise_.normal();
    pn.resize(total);
    internal::fillRealGaussian(rng_phase_noise_, std::sqrt(kTwoPi * lw / fs), pn.data(), total, scratch_);
    double acc = phase_noise_rad_;
    for (int n = 0; n < total; ++n) {
      const double step = pn[n];
      pn[n] = acc;
      acc += step;
    }
    phase_noise_rad_ = acc;
    pn_ptr = pn.data();
  }
  last_end_ns_ = t + secondsToNs(total / fs);

  tone_.resize(total);
  const double theta0 = kTwoPi * frac(tone_hz_ * nsToSeconds(t));
  renderTone(theta0, kTwoPi * tone_hz_ / fs, pn_ptr, tone_.data(), total, phase_, scratch_);

  // Switching instants (fractional samples): slot k starts at k * slot + jitter.
  std::vector<double>& sw = switch_samples_;
  sw.resize(slots + 1);
  sw[0] = next_first_jitter_;
  for (int k = 1; k <= slots; ++k) sw[k] = static_cast<double>(k) * rx.slot_samples + drawJitter();
  next_first_jitter_ = sw[slots] - static_cast<double>(total);

  const std::complex<float> g_ref(cached_gains_[ref]);
  for (int n = 0; n < total; ++n) c.ch1[n] += tone_[n] * g_ref;
  addSwitched(tone_.data(), cached_gains_, sw.data(), c.ch0.data());

  if (params_.interferer.enabled) {
    const RfInterfererParams& ip = params_.interferer;
    const int taps = static_cast<int>(interferer_taps_.size());
    const int n_white = total + std::max(taps - 1, 0);
    white_.resize(n_white);
    internal::fillComplexGaussian(rng_interferer_, noise_sd, white_.data(), n_white, scratch_);
    interference_.assign(total, std::complex<float>(0.0f, 0.0f));
    if (taps == 0) {
      std::copy(white_.begin(), white_.begin() + total, interference_.begin());
    } else {
      for (int m = 0; m < taps; ++m) {
        const float h = interferer_taps_[m];
        const std::complex<float>* in = white_.data() + m;
        for (int n = 0; n < total; ++n) interference_[n] += h * in[n];
      }
    }
    if (ip.center_offset_hz != 0.0) {
      std::vector<std::complex<float>>& shift = white_;  // the white samples are no longer needed
      renderTone(kTwoPi * frac(ip.center_offset_hz * nsToSeconds(t)), kTwoPi * ip.center_offset_hz / fs, nullptr,
                 shift.data(), total, phase_, scratch_);
      for (int n = 0; n < total; ++n) interference_[n] *= shift[n];
    }
    const double t0 = nsToSeconds(t) - burst_phase_s_;
    for (int n = 0; n < total; ++n)
      if (frac((t0 + n / fs) / burst_period_s_) >= ip.duty_cycle) interference_[n] = 0.0f;
    const std::complex<float> gi_ref(interferer_gains_[ref]);
    for (int n = 0; n < total; ++n) c.ch1[n] += interference_[n] * gi_ref;
    addSwitched(interference_.data(), interferer_gains_, sw.data(), c.ch0.data());
  }
  return c;
}

AoaCycle RfSimulator::simulateCycleNoiseFree(const Eigen::Vector3d& p_AB) const {
  checkBeaconPosition(p_AB);
  const std::vector<std::complex<double>> h = gainsFor(p_AB);
  const RfReceiverParams& rx = params_.receiver;
  const int slots = params_.array.ring_elements;
  const int total = rx.slot_samples * slots;
  AoaCycle c;
  c.t_ns = 0;
  c.sample_rate_hz = rx.sample_rate_hz;
  c.center_frequency_hz = carrierFrequencyHz();
  c.ch0.assign(total, std::complex<float>(0.0f, 0.0f));
  c.ch1.assign(total, std::complex<float>(0.0f, 0.0f));
  std::vector<std::complex<float>> tone(total);
  std::vector<double> phase;
  std::vector<float> scratch;
  const double f = params_.beacon.tone_offset_hz + rx.cfo_hz;
  renderTone(0.0, kTwoPi * f / rx.sample_rate_hz, nullptr, tone.data(), total, phase, scratch);
  std::vector<double> sw(slots + 1);
  for (int k = 0; k <= slots; ++k) sw[k] = static_cast<double>(k) * rx.slot_samples;
  const std::complex<float> g_ref(h[slots]);
  for (int n = 0; n < total; ++n) c.ch1[n] = tone[n] * g_ref;
  addSwitched(tone.data(), h, sw.data(), c.ch0.data());
  return c;
}

}  // namespace leash::sim
