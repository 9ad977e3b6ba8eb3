# The project's own regression gate, AoA half (README "Gating your changes"): a reduced aoa_paper open
# space (12 bearings for 2 s each at 5 Hz, 10 seeds, a coarse noise-free bias scan) that runs in a few
# seconds, and the rules that `leash gate` applies to it against reports/baselines/gate_smoke.json.
# Its following half is gate_smoke_follow.yaml (a spec has one kind). CTest runs both
# (tests/cli/test_gate.py) and shows the gate failing on a deliberately worse build of the estimator
# (--set estimator.type=plain_music).
#
# Every accuracy metric here is deterministic for given seeds, so on one machine a rerun reproduces the
# baseline exactly; the allowances (the registry's gate tolerances) are for changes that are not meant
# as regressions. The one runtime rule is a ratio within the run: the paper estimator's median time per
# estimate against the Bartlett beamformer's (a fixed, simple yardstick), measured by the same build on
# the same machine at the same time.
experiment: gate_smoke
kind: aoa
description: >-
  Regression smoke test: the paper's AoA method in open space (reduced aoa_paper), with a Bartlett
  beamformer as the runtime yardstick.
seeds: {start: 1, count: 10}

variants:
  paper:
    description: the paper's method (MUSIC on the tone front end, cyclic correlation, phase-mode smoothing)
    set: {estimator.type: music}
  bartlett:
    description: the Bartlett beamformer, the yardstick of the runtime ratio
    set: {estimator.type: bartlett}

cases:
  open_space:
    description: open space, beacon in the array plane, diffuse multipath as in aoa_paper

scenario:
  beacon: {frequency_hz: 2.44e9, tone_offset_hz: 50000, tx_power_dbm: 0, antenna_gain_dbi: 0, distance_m: 2.5,
           height_m: 0.7}
  array: {ring_elements: 8, spacing_wavelengths: 0.5, height_m: 0.7, antenna_gain_dbi: 2}
  noise: {mode: link_budget, noise_figure_db: 6, temperature_k: 290, cable_loss_db: 1}
  ground: {enabled: true, reflection_magnitude: 0.3, reflection_phase_deg: 180}
  scatterers: {count: 8, min_distance_m: 1, max_distance_m: 8, min_height_m: 0, max_height_m: 2.5, power_db: -6}

estimator:
  type: music

protocol:
  bearing_start_deg: -180
  bearing_stop_deg: 180
  bearing_step_deg: 30
  duration_s: 2
  rate_hz: 5
  median_window: 3
  outlier_threshold_deg: 20
  bias_floor_step_deg: 30

gate:
  alpha: 0.05
  rules:
    - metric: aoa_abs_error_median_deg
      variants: [paper]
      test: rank
    - metric: aoa_abs_error_p95_deg
      variants: [paper]
    - metric: aoa_bias_floor_max_deg
      variants: [paper]
    - metric: aoa_outlier_rate
      variants: [paper]
      test: fisher
      trials: aoa_estimates
    - metric: aoa_valid_rate
      variants: [paper]
      test: fisher
      trials: aoa_estimates
    - metric: runtime_aoa_p50_ms
      variants: [paper]
      ratio_to: {variant: bartlett}
      tolerance: 1.0
