#include "leash/aoa/snapshots.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "leash/core/error.h"

namespace leash::aoa {

SnapshotLayout::SnapshotLayout(const ArrayGeometry& geometry, const TdmSchedule& schedule,
                               int snapshots_per_slot) {
  schedule.validate();
  const int num_elements = static_cast<int>(geometry.p_AE.size());
  if (geometry.reference_element < 0 || geometry.reference_element >= num_elements)
    throw std::invalid_argument("geometry: reference_element " + std::to_string(geometry.reference_element) +
                                " is not an element index (" + std::to_string(num_elements) + " elements)");
  if (schedule.reference_element != geometry.reference_element)
    throw std::invalid_argument("schedule: reference_element " + std::to_string(schedule.reference_element) +
                                " differs from the geometry's " + std::to_string(geometry.reference_element));
  if (num_elements - 1 < 3)
    throw std::invalid_argument("geometry: expected at least 3 ring elements, got " +
                                std::to_string(num_elements - 1));
  if (snapshots_per_slot < 1)
    throw std::invalid_argument("snapshots_per_slot: expected an integer >= 1, got " +
                                std::to_string(snapshots_per_slot));
  std::vector<int> slot_of_element(num_elements, -1);
  const int slots = static_cast<int>(schedule.sequence.size());
  for (int s = 0; s < slots; ++s) {
    const int e = schedule.sequence[s];
    if (e >= num_elements)
      throw std::invalid_argument("sequence: element " + std::to_string(e) + " does not exist (" +
                                  std::to_string(num_elements) + " elements)");
    if (e == geometry.reference_element)
      throw std::invalid_argument("sequence: slot " + std::to_string(s) + " switches the reference element " +
                                  std::to_string(e));
    if (slot_of_element[e] >= 0)
      throw std::invalid_argument("sequence: element " + std::to_string(e) + " appears in more than one slot");
    slot_of_element[e] = s;
  }
  for (int e = 0; e < num_elements; ++e) {
    if (e == geometry.reference_element) continue;
    if (slot_of_element[e] < 0)
      throw std::invalid_argument("sequence: ring element " + std::to_string(e) + " is never switched in");
    slot_of_ring_.push_back(slot_of_element[e]);
    element_of_ring_.push_back(e);
  }
  snapshots_ = snapshots_per_slot;
  block_ = schedule.usableSamples() / snapshots_per_slot;
  if (block_ < 1)
    throw std::invalid_argument("snapshots_per_slot: " + std::to_string(snapshots_per_slot) +
                                " sub-blocks do not fit in the " + std::to_string(schedule.usableSamples()) +
                                " usable samples of a slot");
  slot_samples_ = schedule.slot_samples;
  settle_ = schedule.settle_samples;
  cycle_samples_ = schedule.cycleSamples();
}

void checkCycle(const AoaCycle& cycle, const SnapshotLayout& layout) {
  const auto n = static_cast<std::size_t>(layout.cycleSamples());
  if (cycle.ch0.size() != n || cycle.ch1.size() != n)
    throw std::invalid_argument("AoaCycle: expected " + std::to_string(n) + " samples per channel, got ch0 " +
                                std::to_string(cycle.ch0.size()) + ", ch1 " + std::to_string(cycle.ch1.size()));
  if (!(cycle.sample_rate_hz > 0) || !std::isfinite(cycle.sample_rate_hz))
    throw std::invalid_argument("AoaCycle: sample_rate_hz must be > 0");
}

void productSnapshots(const AoaCycle& cycle, const SnapshotLayout& layout, Eigen::MatrixXcd& Y) {
  const int b = layout.subBlockSamples();
  const double inv_b = 1.0 / b;
  const std::complex<float>* a = cycle.ch0.data();
  const std::complex<float>* r = cycle.ch1.data();
  for (int e = 0; e < layout.ringElements(); ++e) {
    for (int j = 0; j < layout.snapshotsPerElement(); ++j) {
      const int n0 = layout.blockStart(e, j);
      double re = 0, im = 0;
      for (int n = n0; n < n0 + b; ++n) {
        // a * conj(r)
        const double ar = a[n].real(), ai = a[n].imag(), rr = r[n].real(), ri = r[n].imag();
        re += ar * rr + ai * ri;
        im += ai * rr - ar * ri;
      }
      Y(e, j) = std::complex<double>(re * inv_b, im * inv_b);
    }
  }
}

namespace {

// The mix-down of toneSnapshots: Y(e, j) = z_0(e, j), z_ref(e, j) = z_1(e, j); with `ref_power`, also the
// mean |ch1|^2 of each sub-block (accumulated beside, so z_0 and z_1 are the same bits either way).
void mixDown(const AoaCycle& cycle, const SnapshotLayout& layout, double tone_cycles_per_sample, Eigen::MatrixXcd& Y,
             Eigen::MatrixXcd& z_ref, Eigen::MatrixXd* ref_power) {
  const int b = layout.subBlockSamples();
  const int t = layout.snapshotsPerElement();
  const double w = 2.0 * 3.14159265358979323846 * tone_cycles_per_sample;
  // Per-sample rotation exp(-j w); each sub-block starts from an exactly computed phasor, so the
  // recursion runs over at most B samples and its rounding error stays ~B * 1e-16.
  const double step_re = std::cos(w), step_im = -std::sin(w);
  const std::complex<float>* a = cycle.ch0.data();
  const std::complex<float>* r = cycle.ch1.data();
  const double inv_b = 1.0 / b;
  for (int e = 0; e < layout.ringElements(); ++e) {
    for (int j = 0; j < t; ++j) {
      const int n0 = layout.blockStart(e, j);
      const double phase0 = -w * n0;
      double pr = std::cos(phase0), pi = std::sin(phase0);
      double zar = 0, zai = 0, zbr = 0, zbi = 0;
      for (int n = n0; n < n0 + b; ++n) {
        const double ar = a[n].real(), ai = a[n].imag(), rr = r[n].real(), ri = r[n].imag();
        zar += ar * pr - ai * pi;
        zai += ar * pi + ai * pr;
        zbr += rr * pr - ri * pi;
        zbi += rr * pi + ri * pr;
        const double npr = pr * step_re - pi * step_im;
        pi = pr * step_im + pi * step_re;
        pr = npr;
      }
      Y(e, j) = std::complex<double>(zar * inv_b, zai * inv_b);  // z_0 for now
      z_ref(e, j) = std::complex<double>(zbr * inv_b, zbi * inv_b);
      if (ref_power) {
        double p = 0;
        for (int n = n0; n < n0 + b; ++n) p += std::norm(std::complex<double>(r[n]));
        (*ref_power)(e, j) = p * inv_b;
      }
    }
  }
}

// The product with the reference (see toneSnapshots); with `clean`, the slot reference and the residual
// tone error use only the sub-blocks with clean(e, j) != 0 (a row without any: the element is left out).
void referenceProduct(const SnapshotLayout& layout, bool slot_reference, const Eigen::MatrixXd* clean,
                      Eigen::MatrixXcd& Y, const Eigen::MatrixXcd& z_ref) {
  const int b = layout.subBlockSamples();
  const int t = layout.snapshotsPerElement();
  if (!slot_reference) {
    Y.array() *= z_ref.array().conjugate();
    return;
  }
  // Residual tone error: the phase advance of the reference between adjacent sub-blocks of a slot
  // (differences inside a slot are free of the per-slot common phase jumps that bias the FFT).
  std::complex<double> adv = 0;
  for (int e = 0; e < layout.ringElements(); ++e)
    for (int j = 0; j + 1 < t; ++j)
      if (!clean || ((*clean)(e, j) != 0 && (*clean)(e, j + 1) != 0)) adv += z_ref(e, j + 1) * std::conj(z_ref(e, j));
  const double dw = t > 1 && std::abs(adv) > 0 ? std::arg(adv) / b : 0.0;  // [rad per sample]
  for (int e = 0; e < layout.ringElements(); ++e) {
    std::complex<double> zb = 0;
    int used = 0;
    for (int j = 0; j < t; ++j) {
      const std::complex<double> derotate = std::polar(1.0, -dw * (layout.blockStart(e, j) + 0.5 * (b - 1)));
      Y(e, j) *= derotate;
      if (!clean || (*clean)(e, j) != 0) {
        zb += z_ref(e, j) * derotate;
        ++used;
      }
    }
    if (clean && used == 0) {  // the element is left out: its (unused) product as without rejection
      for (int j = 0; j < t; ++j) zb += z_ref(e, j) * std::polar(1.0, -dw * (layout.blockStart(e, j) + 0.5 * (b - 1)));
      used = t;
    }
    zb /= static_cast<double>(clean ? used : t);
    for (int j = 0; j < t; ++j) Y(e, j) *= std::conj(zb);
  }
}

}  // namespace

void toneSnapshots(const AoaCycle& cycle, const SnapshotLayout& layout, double tone_cycles_per_sample,
                   bool slot_reference, Eigen::MatrixXcd& Y, Eigen::MatrixXcd& z_ref) {
  mixDown(cycle, layout, tone_cycles_per_sample, Y, z_ref, nullptr);
  referenceProduct(layout, slot_reference, nullptr, Y, z_ref);
}

int flagBurstSubBlocks(const Eigen::MatrixXcd& z_ref, const Eigen::MatrixXd& ref_power, const BurstRejection& burst,
                       Eigen::MatrixXd& clean, std::vector<double>& median_scratch) {
  const auto n = z_ref.rows(), t = z_ref.cols();
  // q(e, j): reference power outside the tone. Written into `clean` first, then replaced by the flags.
  for (Eigen::Index e = 0; e < n; ++e)
    for (Eigen::Index j = 0; j < t; ++j) clean(e, j) = std::max(ref_power(e, j) - std::norm(z_ref(e, j)), 0.0);
  median_scratch.resize(static_cast<std::size_t>(n * t));
  for (Eigen::Index e = 0; e < n; ++e)
    for (Eigen::Index j = 0; j < t; ++j) median_scratch[static_cast<std::size_t>(e * t + j)] = clean(e, j);
  const auto mid = median_scratch.begin() + static_cast<std::ptrdiff_t>(median_scratch.size() / 2);
  std::nth_element(median_scratch.begin(), mid, median_scratch.end());
  double median = *mid;
  if (median_scratch.size() % 2 == 0) median = 0.5 * (median + *std::max_element(median_scratch.begin(), mid));
  const double limit = median * std::pow(10.0, burst.threshold_db / 10.0);
  int flagged = 0, inside = 0;
  for (Eigen::Index e = 0; e < n; ++e) {
    int kept = 0;
    for (Eigen::Index j = 0; j < t; ++j) {
      const bool corrupt = clean(e, j) > limit;
      flagged += corrupt ? 1 : 0;
      kept += corrupt ? 0 : 1;
      clean(e, j) = corrupt ? 0.0 : 1.0;
    }
    if (kept < burst.min_clean_subblocks) ++inside;
  }
  const bool leave_out = inside <= burst.max_left_out_elements;
  for (Eigen::Index e = 0; e < n && inside > 0; ++e)
    if (clean.row(e).sum() < burst.min_clean_subblocks) {
      if (leave_out)
        clean.row(e).setZero();
      else
        clean.row(e).setOnes();
    }
  return flagged;
}

int toneSnapshotsRejectingBursts(const AoaCycle& cycle, const SnapshotLayout& layout, double tone_cycles_per_sample,
                                 bool slot_reference, const BurstRejection& burst, Eigen::MatrixXcd& Y,
                                 Eigen::MatrixXcd& z_ref, Eigen::MatrixXd& ref_power, Eigen::MatrixXd& clean,
                                 std::vector<double>& median_scratch) {
  mixDown(cycle, layout, tone_cycles_per_sample, Y, z_ref, &ref_power);
  flagBurstSubBlocks(z_ref, ref_power, burst, clean, median_scratch);
  const int left_out = static_cast<int>(clean.size() - static_cast<Eigen::Index>(clean.sum()));
  referenceProduct(layout, slot_reference, left_out > 0 ? &clean : nullptr, Y, z_ref);
  return left_out;
}

void checkBurstLeftOut(bool rejecting, int num_sources, int ring_elements, int max_left_out_elements) {
  if (rejecting && num_sources >= ring_elements - max_left_out_elements)
    throw ParamError("burst_max_left_out_elements", "expected an integer < " + std::to_string(ring_elements - num_sources) +
                                                        " (the ring elements - num_sources), got " +
                                                        std::to_string(max_left_out_elements));
}

}  // namespace leash::aoa
