# The beacon above the array plane (reference/aoa.md, "Elevation"; issue 12): at following distance a
# beacon held at hip or hand height is 5-20 deg above an array 0.7 m up on the robot (10 deg at 1.7 m,
# 16 deg at 1.07 m). The phase-mode transform of the paper's method assumes the plane: its modes +-1
# carry J_1(k r cos el), which vanishes near 21 deg on this ring, while the ground image (about 50 deg
# below the plane) keeps its mode +-1 gain. Plain MUSIC's in-plane manifold degrades more slowly;
# azimuth-elevation MUSIC searches the elevation too.
#
# Cases: elevation 0, 5, 10, 16, 21, 25, 30 deg at 1.2 m and 2.5 m horizontal range, named e<deg>_r<m>.
# The beacon height is 0.7 m + range * tan(elevation), rounded to 0.1 mm (elevation within 0.01 deg).
# Everything else is aoa_paper.yaml's open_space scenario (ground, scatterers, hardware defaults), with
# 10 s per bearing instead of 60 (the error of a position is mostly static: scatterers and calibration
# are drawn per seed, so 20 seeds x 12 bearings = 240 sites per case count, not the cycles) and no bias
# floor: 1,120 runs of 600 cycles (four estimators), 12 minutes on 2 cores of a loaded VM.
experiment: aoa_elevation
kind: aoa
description: >-
  Beacon elevation 0-30 deg at 1.2 m and 2.5 m, open space with ground and scatterers: the paper's method,
  plain MUSIC and azimuth-elevation MUSIC on the same seeds.
seeds: {start: 1, count: 20}

variants:
  paper:
    description: the paper's method (tone + cyclic + phase_mode_fb, no bias correction)
    set: {estimator.type: music, estimator.music.bias_correction: false}
  plain_music:
    description: the paper's baseline, element-space MUSIC on the reference product (eq. 1), in-plane manifold
    set: {estimator.type: plain_music}
  azel_music:
    description: azimuth-elevation MUSIC on the tone front end with the cyclic correlation (beyond the paper)
    set: {estimator.type: azel_music}
  candidates:
    description: azel_music and the paper's method merged, the first chosen by azel_music's spectrum (beyond the paper)
    set: {estimator.type: candidates}

cases:
  e0_r1.2:
    description: beacon 0 deg above the array plane at 1.2 m
    set: {scenario.beacon.distance_m: 1.2, scenario.beacon.height_m: 0.7000}
  e5_r1.2:
    description: beacon 5 deg above the array plane at 1.2 m
    set: {scenario.beacon.distance_m: 1.2, scenario.beacon.height_m: 0.8050}
  e10_r1.2:
    description: beacon 10 deg above the array plane at 1.2 m
    set: {scenario.beacon.distance_m: 1.2, scenario.beacon.height_m: 0.9116}
  e16_r1.2:
    description: beacon 16 deg above the array plane at 1.2 m
    set: {scenario.beacon.distance_m: 1.2, scenario.beacon.height_m: 1.0441}
  e21_r1.2:
    description: beacon 21 deg above the array plane at 1.2 m
    set: {scenario.beacon.distance_m: 1.2, scenario.beacon.height_m: 1.1606}
  e25_r1.2:
    description: beacon 25 deg above the array plane at 1.2 m
    set: {scenario.beacon.distance_m: 1.2, scenario.beacon.height_m: 1.2596}
  e30_r1.2:
    description: beacon 30 deg above the array plane at 1.2 m
    set: {scenario.beacon.distance_m: 1.2, scenario.beacon.height_m: 1.3928}
  e0_r2.5:
    description: beacon 0 deg above the array plane at 2.5 m
    set: {scenario.beacon.distance_m: 2.5, scenario.beacon.height_m: 0.7000}
  e5_r2.5:
    description: beacon 5 deg above the array plane at 2.5 m
    set: {scenario.beacon.distance_m: 2.5, scenario.beacon.height_m: 0.9187}
  e10_r2.5:
    description: beacon 10 deg above the array plane at 2.5 m
    set: {scenario.beacon.distance_m: 2.5, scenario.beacon.height_m: 1.1408}
  e16_r2.5:
    description: beacon 16 deg above the array plane at 2.5 m
    set: {scenario.beacon.distance_m: 2.5, scenario.beacon.height_m: 1.4169}
  e21_r2.5:
    description: beacon 21 deg above the array plane at 2.5 m
    set: {scenario.beacon.distance_m: 2.5, scenario.beacon.height_m: 1.6597}
  e25_r2.5:
    description: beacon 25 deg above the array plane at 2.5 m
    set: {scenario.beacon.distance_m: 2.5, scenario.beacon.height_m: 1.8658}
  e30_r2.5:
    description: beacon 30 deg above the array plane at 2.5 m
    set: {scenario.beacon.distance_m: 2.5, scenario.beacon.height_m: 2.1434}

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
  duration_s: 10
  rate_hz: 5
  median_window: 3
  outlier_threshold_deg: 20
  bias_floor_step_deg: 0
