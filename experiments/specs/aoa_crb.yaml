# The physical limit: RMSE of both estimators against the Cramer-Rao bound over an SNR sweep.
#
# Free space, an ideal array, no impairments: the only error source left is receiver noise, so the
# estimators can be compared with the bound of the configuration (metrics: aoa_crb_deg, the deterministic
# CRB of the effective reference-product snapshots; aoa_snapshots and aoa_snapshot_snr_db state T and the
# per-snapshot SNR it assumes). SNR is the per-sample, per-channel beacon-to-noise ratio at the receiver.
# The median filter is off (window 1): the bound is for one estimate, and a median of three would
# undercut it. The sweep reaches below 0 dB to show the threshold region, where the per-snapshot SNR
# falls towards 0 dB and outliers appear.
experiment: aoa_crb
kind: aoa
description: >-
  RMSE of the paper's estimator (tone front end, dual-channel cyclic correlation, phase-mode FB smoothing)
  and of plain MUSIC against sqrt(CRB), free space, ideal array, SNR -20..30 dB.
seeds: {start: 1, count: 20}

variants:
  paper:
    description: the paper's method (tone + cyclic + phase_mode_fb), no bias correction (as in the paper)
    set: {estimator.type: music, estimator.music.bias_correction: false}
  paper_debiased:
    description: the paper's method with the tabulated mode-aliasing bias removed (leash's addition)
    set: {estimator.type: music, estimator.music.bias_correction: true}
  plain_music:
    description: element-space MUSIC on the reference product (eq. 1), sample covariance
    set: {estimator.type: plain_music}

cases:
  snr:
    description: per-sample, per-channel SNR of the direct path
    sweep:
      path: scenario.noise.snr_db
      values: [-20, -15, -10, -5, 0, 5, 10, 15, 20, 25, 30]
      name: "snr_{value}db"

scenario:
  noise: {mode: snr, snr_db: 20}
  ground: {enabled: false}
  walls: []
  second_order_reflections: false
  scatterers: {count: 0}
  hardware:
    gain_error_std_db: 0
    phase_error_std_deg: 0
    position_error_std_m: 0
    coupling_db: -200            # -200 dB = exactly no coupling
    reference_coupling_db: -200
  receiver:
    switch_jitter_std_samples: 0
    phase_noise_linewidth_hz: 0
    cfo_std_hz: 0

protocol:
  bearing_step_deg: 30
  duration_s: 20                 # 100 estimates per bearing, 1200 per run
  median_window: 1
  bias_floor_step_deg: 1
