# Identity against the AoA sensor's error level (issue 9): the three-people scene of the leader selection
# (scenes/leader_selection.yaml: the leader walks around the bystander on its left) with the diffuse
# multipath power of the world's scatterers (scene.aoa.world.scatterers.power_db, the one RF parameter
# fitted to the paper's open-space error: -15 dB) swept from -25 dB (cleaner than the paper's sensor) to
# 0 dB (scattered power equal to the direct path's), one case per level. The robot is moved by the oracle follower
# (pipeline.planner oracle_follower, mode trail: 1.5 m behind the TRUE leader along the leader's own path, so
# it passes people where the leader did), so every tracker sees the same robot motion; aoa_in_gate_rate and
# aoa_abs_error_* give the bearing's quality at each level beside leader_id_accuracy.
#
# Variants: paper (the paper's fusion tracker), nearest_person (vision + LiDAR, no beacon), no_aoa (the
# paper's tracker without the AoA check after the first lock), paper_candidates (the paper's tracker on the
# candidates estimator's bearing candidates, issue 12) and beacon_only (AoA bearing + LiDAR range, no
# identity); the truth (oracle_leader) is left out, since the AoA level does not touch it
# (tracking_occlusion.yaml's walk_around has this scene's three people, the leader hiding behind one, with
# it). Adding a tracker is a 3-line variant (description, set: {pipeline.tracker.type: NAME}); the sweep
# and the planner stay as they are.
experiment: tracking_aoa_noise
kind: follow
description: >-
  Leader identity against the diffuse multipath power of the AoA channel (-25 to 0 dB), three people, the
  leader walking around one of them; the robot follows the true leader (oracle_follower).
seeds: {start: 1, count: 20}

variants:
  paper:
    description: the paper's fusion tracker (AoA-gated box, LiDAR cluster, EKF, re-selection on persistent disagreement)
    set: {pipeline.tracker.type: paper}
  nearest_person:
    description: the nearest detected person at every update (vision + LiDAR, no beacon, no identity)
    set: {pipeline.tracker.type: nearest_person}
  no_aoa:
    description: the paper's tracker with the AoA check switched off after the first lock (ablation)
    set: {pipeline.tracker.type: no_aoa}
  paper_candidates:
    description: the paper's tracker on the bearing candidates of the candidates estimator (gate on any candidate, weighted by power; monitor on the nearest)
    set: {pipeline.tracker.type: paper_candidates}
  beacon_only:
    description: the beacon-only tracker (plain MUSIC bearing + LiDAR sector range), no identity
    set: {pipeline.tracker.type: beacon_only}

cases:
  diffuse:
    description: the diffuse multipath power of the world's scatterers relative to the direct path [dB]
    sweep: {path: scene.aoa.world.scatterers.power_db, values: [-25, -15, -10, -5, 0], name: "diffuse_{value}db"}

scene_file: scenes/leader_selection.yaml
scene:
  duration_s: 25

pipeline:
  follow:
    type: paper
    paper: {distance_m: 1.5, angle_deg: 180}
  planner:
    type: oracle_follower
    oracle_follower: {mode: trail, trail_distance_m: 1.5}
  rates: {tracker_hz: 10, planner_hz: 50}

output:
  write_logs: true
