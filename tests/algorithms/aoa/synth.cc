#include "synth.h"

#include <cmath>

#include "leash/core/angles.h"

namespace leash::aoa::test {

SynthConfig paperConfig() {
  SynthConfig c;
  const double lambda = kSpeedOfLight / c.carrier_hz;
  c.geometry = ArrayGeometry::uniformCircular(8, ArrayGeometry::ucaRadiusForSpacing(8, lambda / 2));
  return c;
}

SensorSetup setupOf(const SynthConfig& c) { return SensorSetup{c.geometry, c.schedule, c.carrier_hz}; }

Eigen::Vector3d sourceAt(double bearing_rad, double distance_m) {
  return {distance_m * std::cos(bearing_rad), distance_m * std::sin(bearing_rad), 0.0};
}

AoaCycle synthesize(const SynthConfig& c, Rng& rng, std::int64_t cycle_index) {
  const double k = kTwoPi * c.carrier_hz / kSpeedOfLight;
  const int n_total = c.schedule.cycleSamples();
  const int ref = c.geometry.reference_element;
  const int num_elements = static_cast<int>(c.geometry.p_AE.size());
  // Complex channel gain of every element: sum over paths of g exp(-j k |p_e - p_src|).
  std::vector<std::complex<double>> h(num_elements), hi(num_elements);
  for (int e = 0; e < num_elements; ++e) {
    for (const Path& p : c.paths)
      h[e] += p.gain * std::polar(1.0, -k * (c.geometry.p_AE[e] - p.p_A_source).norm());
    hi[e] = std::polar(1.0, -k * (c.geometry.p_AE[e] - c.interferer.p_A_source).norm());
  }
  const double noise_var = std::isfinite(c.snr_db) ? std::pow(10.0, -c.snr_db / 10.0) : 0.0;
  const double interferer_amp = std::sqrt(std::pow(10.0, c.interferer.power_db / 10.0));
  Rng noise = rng.child("noise"), jitter = rng.child("jitter"), intf = rng.child("interferer");
  std::vector<double> slot_phase(c.schedule.sequence.size());
  for (double& p : slot_phase) p = c.slot_phase_jitter_rad > 0 ? jitter.normal(0.0, c.slot_phase_jitter_rad) : 0.0;

  AoaCycle cycle;
  cycle.t_ns = 0;
  cycle.sample_rate_hz = c.sample_rate_hz;
  cycle.center_frequency_hz = c.carrier_hz - c.tone_offset_hz;
  cycle.ch0.resize(n_total);
  cycle.ch1.resize(n_total);
  const std::int64_t n0 = cycle_index * n_total;
  for (int n = 0; n < n_total; ++n) {
    const int slot = n / c.schedule.slot_samples;
    const int in_slot = n % c.schedule.slot_samples;
    const int e = c.schedule.sequence[slot];
    // Phase of the tone at absolute sample n0 + n, reduced before scaling to keep precision.
    const double cycles = std::fmod(c.tone_offset_hz / c.sample_rate_hz * static_cast<double>(n0 + n), 1.0);
    const std::complex<double> carrier = std::polar(1.0, kTwoPi * cycles + c.lo_phase_rad + slot_phase[slot]);
    std::complex<double> x0 = h[e] * carrier, x1 = h[ref] * carrier;
    if (c.interferer.enabled) {
      const std::complex<double> s = intf.complexNormal(1.0) * interferer_amp * std::polar(1.0, slot_phase[slot]);
      if (n >= c.interferer.on_begin && n < c.interferer.on_end) {
        x0 += s * hi[e];
        x1 += s * hi[ref];
      }
    }
    if (noise_var > 0) {
      x0 += noise.complexNormal(noise_var);
      x1 += noise.complexNormal(noise_var);
    }
    if (in_slot < c.schedule.settle_samples) x0 = noise.complexNormal(c.settle_transient_power);
    cycle.ch0[n] = std::complex<float>(x0);
    cycle.ch1[n] = std::complex<float>(x1);
  }
  return cycle;
}

}  // namespace leash::aoa::test
