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

}  // namespace leash::aoa
