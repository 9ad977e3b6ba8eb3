#pragma once
/// @file classic_estimators.h
/// Classic AoA estimators the paper's method is compared against, on the same snapshots: the
/// product front end (paper eq. 1: per sub-block mean of ch0 * conj(ch1)), the sample covariance R,
/// and the element-space UCA manifold a(phi) of leash_aoa.
///
/// - `plain_music`: the paper's baseline, element-space MUSIC (Schmidt 1986) on R. It is
///   leash::aoa::MusicEstimator with front_end = product, correlation = sample, smoothing = none
///   forced: the spec's front_end / correlation / smoothing / num_modes / whiten / bias_correction
///   fields are ignored.
/// - `bartlett`: delay-and-sum beamformer, P(phi) = a^H R a / (a^H a).
/// - `mvdr`: Capon's minimum-variance distortionless response, P(phi) = a^H a / (a^H (R + d I)^-1 a)
///   with d = diagonal_loading * trace(R) / N.
/// Both spectra use the unit-norm steering vector a / ||a||, so for R = P a0 a0^H the peaks are P N
/// (Bartlett) and P N + d (MVDR); peak_db = 10 log10 of the refined peak.
/// For bartlett and mvdr the same fields are ignored too; they use snapshots_per_slot, grid_step_deg
/// and (mvdr) diagonal_loading.

#include "leash/aoa/estimator.h"

namespace leash::baselines::aoa {

/// Registers plain_music, bartlett and mvdr. Throws std::invalid_argument if a name is taken.
void registerBaselineEstimators(leash::aoa::EstimatorRegistry& r);

}  // namespace leash::baselines::aoa
