#pragma once
/// @file tone.h
/// Beacon tone offset estimation on the reference channel, which sees the CW beacon all the time.

#include <complex>
#include <memory>
#include <vector>

namespace leash::aoa {

/// Finds the beacon tone: an FFT (Eigen's unsupported kissfft, single precision) of the first
/// `fft_size` reference samples, the strongest bin whose |frequency| lies in [min_hz, max_hz]
/// (max clipped to Nyquist), refined below one bin with Candan's (2013) three-bin estimator for the
/// rectangular window (bias-corrected Jacobsen), whose error at high SNR is far below 1 % of a bin.
/// Preallocates in the constructor; `estimate` does not allocate.
class ToneOffsetEstimator {
 public:
  /// FFT over the first fft_size samples; fft_size = the largest power of two <= min(samples_available,
  /// max_fft_size). Throws std::invalid_argument if that is < 4.
  explicit ToneOffsetEstimator(int samples_available, int max_fft_size = 1 << 30);
  ~ToneOffsetEstimator();
  ToneOffsetEstimator(ToneOffsetEstimator&&) noexcept;
  ToneOffsetEstimator& operator=(ToneOffsetEstimator&&) noexcept;

  /// FFT length used.
  int fftSize() const { return fft_size_; }

  /// Tone offset from the LO [cycles per sample, in (-0.5, 0.5]] of `reference` (at least fftSize()
  /// samples; throws std::invalid_argument otherwise). `min_cycles` <= |f| <= `max_cycles` bounds the
  /// search (cycles per sample). Returns NaN if no bin lies in the band or the band holds no energy.
  double estimateCyclesPerSample(const std::vector<std::complex<float>>& reference, double min_cycles,
                                 double max_cycles);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int fft_size_ = 0;
};

}  // namespace leash::aoa
