# The example planner of examples/custom_planner (straight_to_goal, registered from outside the leash
# tree) following the true leader (oracle_leader) in open space: the leader walks 6 m ahead, stops, and
# turns left. Two speed limits: with 0.3 m/s the robot falls behind (its path is at most 0.3 m/s x 20 s
# long); with 1.0 m/s it keeps up. Run with the executable the example builds:
#   build-example/leash_custom run examples/custom_planner/straight.yaml --out /tmp/straight
experiment: custom_planner_straight
kind: follow
description: >-
  The out-of-tree example planner straight_to_goal behind the true leader on an open field, at two
  speed limits.
seeds: {start: 1, count: 1}

variants:
  limit_0_3:
    description: straight_to_goal limited to 0.3 m/s
    set: {pipeline.planner.straight_to_goal.max_speed_mps: 0.3}
  limit_1_0:
    description: straight_to_goal limited to 1.0 m/s
    set: {pipeline.planner.straight_to_goal.max_speed_mps: 1.0}

cases:
  open_field:
    description: open space, the leader walks 6 m, stops and turns left

scene:
  duration_s: 20
  geometry:
    ground: true
  people:
    leader_id: 1
    people:
      - {id: 1, behaviour: path, x_m: 2.0, y_m: 0.0, start_s: 1.0,
         waypoints: [{x_m: 8.0, y_m: 0.0, speed_mps: 0.9, stop_s: 3.0}, {x_m: 8.0, y_m: 3.0, speed_mps: 0.8}]}
  beacon: {height_m: 1.0, offset_forward_m: 0.0, offset_left_m: -0.3}
  robot: {x_m: 0.0, y_m: 0.0, yaw_deg: 0.0}

pipeline:
  tracker: {type: oracle_leader}
  follow:
    type: paper
    paper: {distance_m: 1.5, angle_deg: 180}
  planner:
    type: straight_to_goal
    straight_to_goal: {gain_per_s: 1.0, tolerance_m: 0.1}

output:
  write_logs: false
