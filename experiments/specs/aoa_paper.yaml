# Reproduction of the paper's AoA sensor evaluation ("Results / AoA Sensor"): the beacon stands at a
# fixed position for one minute per bearing, the sensor reports at 5 Hz through a 3-sample median filter,
# and the error is pooled over all bearings of a run. Paper: open space 3 / 11 deg (mean / std), beacon
# 40 cm above the array plane 4 / 14 deg, robot directly next to a wall 7 / 27 deg.
#
# How the scene was chosen (and what was calibrated). Everything below `scenario:` is shared by all cases;
# a case changes only geometry (beacon height, a wall) or adds an interferer. The shared impairments were
# calibrated once, on open_space alone, then frozen; `elevated` and `wall` are predictions and the report
# compares them with the paper. The estimator is never tuned per condition.
#   - Geometry: array on top of ANYmal 0.7 m above ground; beacon held 2.5 m away (a following distance)
#     in the array plane (0.7 m).
#   - Link budget: 0 dBm beacon (the paper's upper bound), 0 dBi handheld antenna, 2 dBi monopoles, 1 dB
#     cable/switch loss, 6 dB noise figure, 1 MS/s: about 59 dB per-sample SNR. Noise is not what limits
#     this sensor (see aoa_crb.yaml for where it would).
#   - Ground: reflection magnitude 0.3, phase 180 deg (vertical polarisation on dry ground near the
#     Brewster angle; the simulator's default).
#   - Diffuse multipath (calibrated): 8 static point scatterers per seed, 1-8 m away, 0-2.5 m high, with
#     a total power of -6 dB relative to the direct path, i.e. a Rician K-factor of 6 dB, typical of
#     short-range line-of-sight links near buildings, trees, people and the robot's own body. This is the
#     one parameter fitted to the paper, on open_space: -8 dB gave too light tails (std ~5 deg), -4 dB too
#     heavy (std ~14 deg with 8 seeds); -6 dB gives about 8 deg.
#   - Hardware (not fitted): calibration residuals 0.5 dB / 3 deg per element, 1 mm element position
#     error, -20 dB adjacent-element coupling, -25 dB ring-to-centre coupling, 0.5-sample switch jitter,
#     5 Hz LO linewidth, 1 kHz CFO spread: the simulator's documented defaults for a bench-calibrated array.
#   - Each seed draws a new set of scatterers, calibration residuals and CFO: a seed is a new place with a
#     freshly calibrated sensor, so the spread over seeds is the spread over sites.
# The two extra conditions test what each half of the paper's method is for:
#   - metal_wall: a metal wall (container, facade; |reflection| 0.95) 1 m beside the robot gives a
#     coherent image almost as strong as the direct path: what spatial smoothing is for.
#   - interferer: a wideband (0.8 MHz), bursty (30 %) in-band source such as Wi-Fi, 4 m away at 100 deg,
#     10 dB stronger per sample than the beacon while on: what the cyclic (tone-selective) front end is for.
experiment: aoa_paper
kind: aoa
description: >-
  The paper's AoA experiment: fixed beacon positions around the robot for one minute each at 5 Hz, median
  filter of 3, in open space, with the beacon 40 cm above the array plane, and next to a wall; plus a metal
  wall and a Wi-Fi-like interferer. The paper's method against plain MUSIC.
seeds: {start: 1, count: 20}

variants:
  paper:
    description: >-
      the paper's method: tone-filtered dual-channel front end, cyclic (lag) correlation, phase-mode
      transform with forward-backward smoothing over three sub-arrays, MUSIC; no bias correction (the
      paper has none)
    set: {estimator.type: music, estimator.music.bias_correction: false}
  plain_music:
    description: the paper's baseline, element-space MUSIC on the reference product X_i * conj(X_r) (eq. 1)
    set: {estimator.type: plain_music}
  azel_music:
    description: >-
      beyond the paper: azimuth-elevation MUSIC (element-space manifold with elevation, joint search) on the
      tone front end with the cyclic correlation
    set: {estimator.type: azel_music}
  candidates:
    description: >-
      beyond the paper: azel_music and the paper's method merged into one candidate list, the first chosen by
      azel_music's spectrum at each direction, with the scenario's walls as the known map
    set: {estimator.type: candidates}

cases:
  open_space:
    description: open space, beacon in the array plane (paper 3 / 11 deg)
  elevated:
    description: beacon 40 cm above the array plane (paper 4 / 14 deg)
    set: {scenario.beacon.height_m: 1.1}
  wall:
    description: >-
      robot directly next to a wall (paper 7 / 27 deg): reinforced concrete 0.3 m to the robot's left,
      |reflection| 0.7 (vertical polarisation at 50-80 deg incidence); the beacon stays on the open side,
      bearings -180..0 deg every 15 deg
    set:
      scenario.walls: [{distance_m: 0.3, azimuth_deg: 90, reflection_magnitude: 0.7, reflection_phase_deg: 180,
                        transmission_loss_db: 15}]
      protocol.bearing_start_deg: -180
      protocol.bearing_stop_deg: 15
      protocol.bearing_step_deg: 15
  metal_wall:
    description: a metal wall 1 m to the robot's left (|reflection| 0.95), beacon on the open side
    set:
      scenario.walls: [{distance_m: 1.0, azimuth_deg: 90, reflection_magnitude: 0.95, reflection_phase_deg: 180,
                        transmission_loss_db: 40}]
      protocol.bearing_start_deg: -180
      protocol.bearing_stop_deg: 15
      protocol.bearing_step_deg: 15
  interferer:
    description: open space plus a wideband bursty in-band interferer (Wi-Fi-like) from 100 deg, 10 dB above the beacon
    set:
      scenario.interferer: {enabled: true, azimuth_deg: 100, distance_m: 4, height_m: 0.7, inr_db: 69,
                            bandwidth_hz: 800000, duty_cycle: 0.3, burst_duration_s: 0.002}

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
  duration_s: 60
  rate_hz: 5
  median_window: 3
  outlier_threshold_deg: 20
  bias_floor_step_deg: 1
