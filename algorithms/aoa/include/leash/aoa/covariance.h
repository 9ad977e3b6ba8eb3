#pragma once
/// @file covariance.h
/// Correlation matrices of the snapshot matrix Y (N elements x T snapshots).

#include <Eigen/Core>

namespace leash::aoa {

/// Sample covariance R = (1/T) sum_j y[j] y[j]^H (N x N, Hermitian). `R` must already be N x N.
void sampleCovariance(const Eigen::MatrixXcd& Y, Eigen::MatrixXcd& R);

/// Cyclic (lag) correlation C = 1/(T - lag) sum_{j < T - lag} y[j] y[j + lag]^H (N x N).
///
/// The dual-channel cyclic MUSIC idea (IEEE 8695705; Gardner's cyclic correlation): after the
/// tone front end each snapshot is the beacon term s a (s the same in every sub-block, because the
/// mix-down at the beacon tone and the product with the reference remove the tone's rotation and the
/// LO phase) plus noise terms that are independent between disjoint sub-blocks. Correlating sub-block
/// j with sub-block j + lag therefore keeps |s|^2 a a^H while every noise product has zero mean,
/// so unlike R there is no noise floor sigma^2 I; the same holds for any signal that is not
/// coherent with the beacon over one lag. C is not Hermitian: take its subspace from an SVD.
/// What it cannot remove is a term with a non-zero mean in y itself: a wideband interferer seen by
/// both channels leaves E[z_0 conj(z_1)] = (P_I / B) h_I,e conj(h_I,ref) in every sub-block; the
/// tone front end's slot reference (toneSnapshots) shrinks that term by another factor T. With the
/// slot reference the reference noise is shared by the sub-blocks of a slot, which leaves an equal
/// term |s|^2 sigma^2 / (T B) on the diagonal of C only (white across elements, harmless to MUSIC).
/// Requires T > lag (else C is set to zero). `C` must already be N x N.
void cyclicCorrelation(const Eigen::MatrixXcd& Y, int lag, Eigen::MatrixXcd& C);

/// The correlation of snapshots some of which are left out (burst rejection, snapshots.h): with
/// w(e, j) = clean(e, j) in {0, 1},
///   C(e, f) = sum_j w(e, j) w(f, j + lag) y_e[j] conj(y_f[j + lag]) / sum_j w(e, j) w(f, j + lag),
/// j < T - lag; lag 0 is the sample covariance, lag >= 1 the cyclic correlation. Each entry averages
/// the pairs of its two elements that are both clean: the beacon term is the same in every sub-block, so
/// every entry still estimates |s|^2 a_e conj(a_f). An entry without a clean pair (possible when both
/// elements keep few sub-blocks) averages all its pairs, as without rejection.
///
/// An element whose row of `clean` is all 0 is left out: its row and column of C are 0. Then C is
/// block diagonal with a zero block for the left-out elements; their unit vectors lie in the noise
/// subspace (eigenvalue or singular value 0) and the signal subspace is zero on them, so the MUSIC cost
/// of the full manifold is (L + (N - L) cost') / N and its signal fraction (N - L) / N fraction', with
/// cost', fraction' those of element-space MUSIC on the N - L kept elements: the same peaks, on the
/// array without the left-out elements (needs num_sources < N - L). A beamspace transform mixing all
/// elements (phase modes) gets no such property: do not leave elements out there.
/// Requires T > lag (else C is set to zero). `C` must already be N x N; does not allocate.
void maskedCorrelation(const Eigen::MatrixXcd& Y, const Eigen::MatrixXd& clean, int lag, Eigen::MatrixXcd& C);

}  // namespace leash::aoa
