# Open space, nothing to avoid: the leader walks a loop with turns and two stops on flat ground. The
# baseline case of leader following: what a follower does when only the following matters.
# The robot is moved here by a scripted drive along the leader's route (a test driver, for recordings and
# the simulator's speed); the follow experiments (follow_beacon.yaml) use the scene with a pipeline.
experiment: open_field
kind: scene
description: >-
  Open field: the leader walks a 6 m x 5 m loop with turns and two stops; no obstacles, no other people.
seeds: {start: 1, count: 3}

cases:
  loop:
    description: the leader's loop with stops, robot starting 2 m behind the leader

scene:
  duration_s: 60
  geometry:
    ground: true
  people:
    leader_id: 1
    people:
      - {id: 1, behaviour: path, x_m: 2.0, y_m: 0.0, start_s: 2.0,
         waypoints: [{x_m: 8.0, y_m: 0.0, speed_mps: 0.9, stop_s: 4.0}, {x_m: 8.0, y_m: 5.0, speed_mps: 0.8},
                     {x_m: 2.0, y_m: 6.0, speed_mps: 1.0, stop_s: 5.0}, {x_m: -1.0, y_m: 3.0, speed_mps: 0.8},
                     {x_m: 2.0, y_m: 0.0, speed_mps: 0.9}]}
  beacon: {height_m: 1.0, offset_forward_m: 0.0, offset_left_m: -0.3}
  robot: {x_m: 0.0, y_m: 0.0, yaw_deg: 0.0}
  aoa:
    rate_hz: 5
    rf:
      noise: {mode: link_budget}

drive:
  type: path
  start_s: 3.0
  speed_mps: 0.7
  waypoints: [{x_m: 6.5, y_m: 0.0}, {x_m: 6.8, y_m: 4.0}, {x_m: 2.5, y_m: 4.8}, {x_m: 0.5, y_m: 2.5}]
