# A person blocking the robot's path (paper, the obstacle-course repetition "while having someone else
# block the robot's path"): in the paper's obstacle course, a bystander walks into the robot's way at
# t = 8 s and stays 1.5 m in front of it while the leader walks on; and the same in open space. Every
# planner is fed the true leader (oracle_leader).
#
# Variants (the same tracker, set-point and seeds): rmp (the paper's planner: the bystander is a 3D box
# from the detector and the depth image, kept out of the map), rmp_flat (the single-resolution query),
# beacon_only (no avoidance), ompl (the sampling baseline: OMPL RRTConnect in SE(2) with FCL footprint
# checks on the same map and people boxes, pure pursuit).
#
#   leash run experiments/specs/nav_blocker.yaml --jobs 2
experiment: nav_blocker
kind: follow
description: >-
  A bystander steps into the robot's path and stays there, in the obstacle course and in open space;
  RMP, its flat-map ablation, the no-avoidance follower and the OMPL baseline on the same seeds.
seeds: {start: 1, count: 20}

variants:
  rmp:
    description: the paper's RMP planner on the multi-resolution occupancy map
    set: {pipeline.planner.type: rmp}
  rmp_flat:
    description: the RMP planner with the single-resolution (flat) obstacle query
    set: {pipeline.planner.type: rmp_flat}
  rmp_guard:
    description: the paper's RMP planner with the clearance guard (leash's addition, not in the paper; clearance_guard.h)
    set: {pipeline.planner.type: rmp, pipeline.planner.rmp.guard.enabled: true}
  rmp_flat_guard:
    description: rmp_flat with the clearance guard
    set: {pipeline.planner.type: rmp_flat, pipeline.planner.rmp_flat.guard.enabled: true}
  beacon_only:
    description: the no-avoidance follower (turn to the leader, hold the distance)
    set: {pipeline.planner.type: beacon_only}
  ompl:
    description: the sampling baseline (OMPL RRTConnect in SE(2), FCL checks, pure pursuit) on the same map and people boxes
    set: {pipeline.planner.type: ompl}

cases:
  course_blocked:
    description: the obstacle course; a bystander walks into the robot's path at t = 8 s, 1.5 m in front of it
    set: {scene_file: scenes/obstacle_course.yaml, scene_case: blocked}
  open_blocked:
    description: >-
      open space, the leader walks 9 m straight on and stops; a bystander walks into the robot's path at
      t = 6 s, 1.5 m in front of it
    set:
      scene_file: scenes/open_field.yaml
      scene.duration_s: 30
      scene.people.people:
        - {id: 1, behaviour: path, x_m: 2.0, y_m: 0.0, start_s: 2.0,
           waypoints: [{x_m: 11.0, y_m: 0.0, speed_mps: 0.8, stop_s: 30.0}]}
        - {id: 2, behaviour: block_robot, x_m: 4.0, y_m: 3.0, trigger_s: 6.0, distance_ahead_m: 1.5}

pipeline:
  tracker: {type: oracle_leader}
  follow:
    type: paper
    paper: {distance_m: 1.5, angle_deg: 180}
  rates: {tracker_hz: 10, planner_hz: 50}

output:
  write_logs: true
