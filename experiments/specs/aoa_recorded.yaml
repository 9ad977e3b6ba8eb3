# The estimators on a SigMF recording of the switched array (format: DESIGN.md "AoA recordings";
# extension: datasets/recorded/leash_tdm.sigmf-ext.md), scored per capture segment against the
# recording's spatial:emitter_bearing. Any recording in that layout works, also one made with your own
# hardware and tools:
#   leash run experiments/specs/aoa_recorded.yaml --set source.path=FILE.sigmf-meta
# The default is the recording leash ships, written by
#   leash record experiments/specs/aoa_paper.yaml --case open_space --set protocol.duration_s=1 --out DIR
# (open_space, seed 1: 12 bearings x 1 s at 5 Hz, one TDM cycle per 0.2 s frame, ci16_le).
# The estimators are deterministic, so one seed suffices; the protocol's rate picks one cycle per
# 1 / rate_hz of recording (every cycle of this duty-cycled file; every 24th of a continuous one).
experiment: aoa_recorded
kind: aoa
description: >-
  The paper's method, plain MUSIC and azimuth-elevation MUSIC on a SigMF recording of the 8+1 switched array, scored against the
  recording's ground-truth bearing per capture segment (default: the recording shipped with leash).
seeds: {start: 1, count: 1}

variants:
  paper:
    description: the paper's method (tone + cyclic + phase_mode_fb, no bias correction)
    set: {estimator.type: music, estimator.music.bias_correction: false}
  plain_music:
    description: element-space MUSIC on the reference product (eq. 1)
    set: {estimator.type: plain_music}
  azel_music:
    description: azimuth-elevation MUSIC on the tone front end with the cyclic correlation (beyond the paper)
    set: {estimator.type: azel_music}
  candidates:
    description: azel_music and the paper's method merged into one candidate list (beyond the paper); no known walls
    set: {estimator.type: candidates}

cases:
  recording:
    description: every capture segment of the recording at source.path

source:
  type: recorded
  path: ../../datasets/recorded/data/aoa_demo_open_space.sigmf-meta

protocol:
  rate_hz: 5
  median_window: 3
  outlier_threshold_deg: 20
  bias_floor_step_deg: 0   # needs the simulator; a recording has no noise-free twin
