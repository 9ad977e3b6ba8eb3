# The project's own regression gate, following half (README "Gating your changes"; the AoA half and the
# rationale are in gate_smoke.yaml): the related work's beacon-only follower in open space for 6 s, 9
# seeds, gated by `leash gate` against reports/baselines/gate_smoke_follow.json. CTest shows the gate
# failing on a deliberately worse tracker (--set pipeline.tracker.beacon_only.median_window=25: a wide
# AoA median filter that lags the walking leader).
#
# Deterministic metrics for given seeds; the runtime rule is a ratio within the run: the tracker's median
# time per call against the RF simulator's, both measured in the same runs.
experiment: gate_smoke_follow
kind: follow
description: >-
  Regression smoke test: beacon-only leader following (AoA bearing + LiDAR range, no avoidance) in open
  space.
seeds: {start: 1, count: 9}

variants:
  beacon_only:
    description: beacon-only tracker (plain MUSIC bearing + LiDAR sector range) and the no-avoidance follower
    set: {pipeline.tracker.type: beacon_only, pipeline.planner.type: beacon_only}

cases:
  open_field:
    description: open space, the leader walks the first 6 s of the open_field loop
    set: {scene_file: scenes/open_field.yaml, scene.duration_s: 6}

pipeline:
  follow:
    type: paper
    paper: {distance_m: 1.5, angle_deg: 180}
  rates: {tracker_hz: 10, planner_hz: 50}

gate:
  rules:
    - metric: aoa_abs_error_median_deg
      test: rank
    - metric: aoa_in_gate_rate
    - metric: follow_distance_error_mean_m
      test: rank
    - metric: follow_bearing_error_mean_deg
    - metric: success
      test: fisher
    - metric: collisions_static
    - metric: runtime_tracker_p50_ms
      ratio_to: {metric: runtime_rf_p50_ms}
      tolerance: 1.0
