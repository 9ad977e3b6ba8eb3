# How fast the simulator runs: every shipped scene (experiments/specs/scenes/) with all sensors on and
# the robot walking the scene's fixed path (its `drive:` section), timed with the thread CPU clock of
# the worker process (one core). Reported:
#   realtime_factor            simulated seconds per CPU second of the whole simulator (target >= 20)
#   runtime_lidar_p50_ms       one VLP-16 revolution (28,800 firings)
#   runtime_depth_p50_ms       one 160 x 120 depth image (per camera; four cameras at 15 Hz)
#   runtime_detector_p50_ms    one person-detector call (per camera image)
#   runtime_rf_p50_ms          one TDM cycle of the AoA sensor (8 slots x 1024 samples, two channels)
#   runtime_physics_p50_ms     one physics step (robot, people, FCL clearance) at 200 Hz
# The numbers depend on the machine; the report prints the host next to them. Needs
# ../shared/datasets/ethucy/ for the crowd case (see scenes/crowd_ethucy.yaml).
experiment: sim_throughput
kind: scene
description: >-
  Simulator throughput on each shipped scene (physics, people, LiDAR, four depth cameras, detector, RF):
  realtime_factor and per-sensor CPU time per call, one core.
seeds: {start: 1, count: 3}

cases:
  obstacle_course:
    description: open field, two chairs, the leader only
    set: {scene_file: scenes/obstacle_course.yaml}
  door:
    description: a wall with a doorway
    set: {scene_file: scenes/door.yaml}
  leader_selection:
    description: three people standing, then the leader walks
    set: {scene_file: scenes/leader_selection.yaml}
  indoor_passersby:
    description: furnished room, ten people
    set: {scene_file: scenes/indoor_passersby.yaml}
  crowd_ethucy:
    description: a replayed ETH/UCY crowd (scenes/crowd_ethucy.yaml; as shipped UCY zara01)
    set: {scene_file: scenes/crowd_ethucy.yaml}

output:
  write_trajectories: false
