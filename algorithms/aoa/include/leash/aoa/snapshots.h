#pragma once
/// @file snapshots.h
/// TDM alignment and the two snapshot front ends.
///
/// A cycle holds one slot per entry of `schedule.sequence`; slot s starts at sample
/// s * slot_samples. The first `settle_samples` of each slot are discarded (switch transient); the
/// remaining usable samples are split into `snapshots_per_slot` sub-blocks of
/// floor(usable / snapshots_per_slot) samples (a remainder at the end of the slot is unused).
/// Snapshot j of ring element e comes from sub-block j of e's slot, so a cycle gives a snapshot
/// matrix Y (N ring elements x T = snapshots_per_slot). Rows follow the ring order of the geometry
/// (all element indices except the reference, ascending).

#include <complex>
#include <vector>

#include <Eigen/Core>

#include "leash/core/aoa_sensor.h"

namespace leash::aoa {

/// Where each snapshot's samples are in a cycle.
class SnapshotLayout {
 public:
  /// Throws std::invalid_argument if the schedule is invalid, the geometry has fewer than 3 ring
  /// elements or a bad reference index (or one that differs from the schedule's), a ring element is not switched in exactly one slot of the
  /// sequence, the sequence names the reference or an unknown element, or a sub-block would be empty.
  SnapshotLayout(const ArrayGeometry& geometry, const TdmSchedule& schedule, int snapshots_per_slot);

  int ringElements() const { return static_cast<int>(slot_of_ring_.size()); }
  int snapshotsPerElement() const { return snapshots_; }
  /// Samples per sub-block (B).
  int subBlockSamples() const { return block_; }
  /// Samples per cycle on each channel.
  int cycleSamples() const { return cycle_samples_; }
  /// First sample (cycle index) of sub-block j of ring element e (row e of Y).
  int blockStart(int ring_index, int j) const {
    return slot_of_ring_[ring_index] * slot_samples_ + settle_ + j * block_;
  }
  /// Geometry index of ring row e.
  int elementIndex(int ring_index) const { return element_of_ring_[ring_index]; }

 private:
  std::vector<int> slot_of_ring_;
  std::vector<int> element_of_ring_;
  int snapshots_ = 1;
  int block_ = 1;
  int slot_samples_ = 1;
  int settle_ = 0;
  int cycle_samples_ = 0;
};

/// Throws std::invalid_argument unless both channels hold layout.cycleSamples() samples and the
/// sample rate is positive and finite.
void checkCycle(const AoaCycle& cycle, const SnapshotLayout& layout);

/// Product front end (paper eq. 1): Y(e, j) = mean over sub-block j of e's slot of ch0 * conj(ch1).
/// `Y` must already be N x T (it is not resized, so the call does not allocate). Does not check sizes.
void productSnapshots(const AoaCycle& cycle, const SnapshotLayout& layout, Eigen::MatrixXcd& Y);

/// Tone front end: with w = 2 pi * tone_cycles_per_sample, z_c(e, j) = mean over sub-block j of
/// ch_c[n] exp(-j w n) (n = the sample's index in the cycle) on both channels, Y(e, j) = z_0 conj(z_1).
/// A wideband interferer passes the sub-block average with 1 / B of its power while the beacon passes
/// whole; the common LO phase cancels in the product.
///
/// With `slot_reference`, z_1 is instead the mean of the reference over the whole usable slot (all T
/// sub-blocks, the same for every j of the slot): the part of an interferer common to both channels
/// that survives in the mean of Y falls from P_I / B to P_I / (T B), and the reference noise by T,
/// while the common phase (constant over a slot) still cancels. Because the slot mean no longer
/// tracks a residual tone error within the slot, the residual is measured first from the phase
/// advance of z_1 between adjacent sub-blocks of each slot and removed from all z before the product.
///
/// `Y` and `z_ref` must already be N x T; `z_ref` receives z_1(e, j) (before any derotation).
void toneSnapshots(const AoaCycle& cycle, const SnapshotLayout& layout, double tone_cycles_per_sample,
                   bool slot_reference, Eigen::MatrixXcd& Y, Eigen::MatrixXcd& z_ref);

/// Burst rejection of the tone front end (beyond the paper): which sub-blocks a wideband burst
/// corrupts, seen on the reference channel (always on, so every sub-block of the cycle has its own
/// reference samples taken at the same instants as the ring element's).
///
/// Detector: per sub-block (e, j) the reference power outside the tone,
///   q(e, j) = mean over the sub-block of |ch1|^2 - |z_1(e, j)|^2
/// (the sub-block's power minus that of its mean at the tone: noise, phase-noise residue and whatever
/// else is on the channel). A sub-block is corrupt if q(e, j) > median over all N x T sub-blocks of q
/// times 10^(threshold_db / 10). The median is the clean level as long as bursts cover less than half of
/// the cycle's sub-blocks (a 30 % duty cycle covers at most about 49 % of an 8.2 ms cycle with 2 ms
/// bursts); otherwise nothing, or too little, is flagged and the cycle is used as without rejection.
///
/// An element with fewer than `min_clean_subblocks` clean sub-blocks has its slot inside a burst. If
/// at most `max_left_out_elements` elements are so, each of them is left out whole (its row of `clean`
/// is all 0: maskedCorrelation zeroes its row and column, and element-space MUSIC then runs on the
/// other elements, see maskedCorrelation); otherwise, and always with max_left_out_elements 0 (the
/// phase-mode transform needs every element), they keep all their sub-blocks (row all 1: used as
/// without rejection).
struct BurstRejection {
  double threshold_db = 20.0;     ///< q above the cycle's median by more than this: corrupt [dB]
  int min_clean_subblocks = 2;    ///< fewer clean sub-blocks than this in an element's slot: inside a burst
  int max_left_out_elements = 0;  ///< at most this many elements inside a burst are left out whole
};

/// Throws ParamError("burst_max_left_out_elements") when `rejecting` and leaving that many of the
/// `ring_elements` out could leave no more elements than `num_sources` (the signal subspace needs more).
void checkBurstLeftOut(bool rejecting, int num_sources, int ring_elements, int max_left_out_elements);

/// The detector above on the reference sub-block means `z_ref` (N x T, before any derotation) and the
/// reference powers `ref_power` (N x T, mean |ch1|^2 per sub-block). Writes `clean` (N x T; 1 = used,
/// 0 = left out; a row of 0 = the element left out) and returns the number of sub-blocks flagged
/// corrupt (before elements inside a burst are kept or left out whole). `median_scratch` is resized to
/// N T. Does not check sizes.
int flagBurstSubBlocks(const Eigen::MatrixXcd& z_ref, const Eigen::MatrixXd& ref_power, const BurstRejection& burst,
                       Eigen::MatrixXd& clean, std::vector<double>& median_scratch);

/// toneSnapshots with burst rejection: the same mix-down, then flagBurstSubBlocks, then the product
/// with the reference where the slot reference (slot_reference) and its residual tone error use the
/// clean sub-blocks only. Corrupt sub-blocks keep their (unused) product in Y; the correlation leaves
/// them out through `clean` (maskedCorrelation). With nothing flagged, Y and z_ref are bit for bit those
/// of toneSnapshots. `Y`, `z_ref`, `ref_power` and `clean` must already be N x T. Returns the number of
/// sub-blocks left out (after the fallback).
int toneSnapshotsRejectingBursts(const AoaCycle& cycle, const SnapshotLayout& layout, double tone_cycles_per_sample,
                                 bool slot_reference, const BurstRejection& burst, Eigen::MatrixXcd& Y,
                                 Eigen::MatrixXcd& z_ref, Eigen::MatrixXd& ref_power, Eigen::MatrixXd& clean,
                                 std::vector<double>& median_scratch);

}  // namespace leash::aoa
