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
  s.sequence.clear();
  for (int e = 0; e < params_.array.ring_elements; ++e) s.sequence.push_back(e);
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
  return pathsTo(p_AB, true_geometry_.p_AE[element]);
}

std::vector<std::complex<double>> RfSimulator::gainsFor(const Eigen::Vector3d& p_AB) const {
  const int n_el = static_cast<int>(true_geometry_.p_AE.size());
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

double RfSimulator::drawJitter() {
  const double sd = params_.receiver.switch_jitter_std_samples;
  if (!(sd > 0.0)) return 0.0;
  return std::clamp(sd * rng_jitter_.normal(), -4.0 * sd, 4.0 * sd);
}

void RfSimulator::addSwitched(const std::complex<float>* carrier, const std::vector<std::complex<double>>& h,
                              const double* switch_samples, std::complex<float>* out) const {
  const int slots = params_.array.ring_elements;  // sequence 0..N-1
  const int total = params_.receiver.slot_samples * slots;
  const double tau = params_.receiver.switch_transient_samples;
  auto clampIndex = [total](double x) { return static_cast<int>(std::clamp(std::ceil(x), 0.0, double(total))); };
  // Before the first switch the port is still on the previous cycle's last element (settled).
  int n = 0;
  const int first = clampIndex(switch_samples[0]);
  const std::complex<float> g_last(h[slots - 1]);
  for (; n < first; ++n) out[n] += carrier[n] * g_last;
  for (int k = 0; k < slots; ++k) {
    const int end = clampIndex(switch_samples[k + 1]);
    const std::complex<double> h_new = h[k], h_old = h[(k + slots - 1) % slots];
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
