# Crowd density sweep (issue 10, item 6): an open plaza (18 m x 12 m, x in [-2, 16], y in [-6, 6], no
# walls or furniture) with social-force walkers (Helbing & Molnar; datasets/sim/docs/people.md) looping
# between two points on opposite edges of the plaza, half of them across the leader's route; one case per
# density from sparse to crowded. The walkers avoid each other and the robot; their speeds are drawn per
# seed (social_force.desired_speed_mean_mps). The leader walks 6 m straight on, 4.7 m to the left and
# stops. Every planner is fed the true leader (oracle_leader). The walkers' start points and routes were
# drawn once (uniformly along the edges, fixed here), so every seed and every planner meets the same routes.
#
# Variants (the same tracker, set-point and seeds): rmp, rmp_flat, beacon_only, ompl. A variant is three lines
# under `variants:` (name, description, set).
#
#   nice -n 10 leash run experiments/specs/nav_crowd_density.yaml --jobs 1
experiment: nav_crowd_density
kind: follow
description: >-
  Leader following across an open plaza among social-force walkers at four densities (4, 8, 14 and 22
  walkers on 216 m^2); RMP, its flat-map ablation and the no-avoidance follower on the same seeds.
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
  sparse:
    description: 4 walkers (0.02 people/m^2)
    set:
      scene.people.people:
        - {id: 1, behaviour: path, x_m: 2.0, y_m: 0.0, start_s: 2.0,
           waypoints: [{x_m: 8.0, y_m: 0.0, speed_mps: 0.8}, {x_m: 12.0, y_m: 2.5, speed_mps: 0.8, stop_s: 30.0}]}
        - {id: 2, behaviour: social_force, x_m: 8.0, y_m: -3.2, loop: true,
           waypoints: [{x_m: 6.6, y_m: 5.5}, {x_m: 8.4, y_m: -5.5}]}
        - {id: 3, behaviour: social_force, x_m: 12.8, y_m: 2.5, loop: true,
           waypoints: [{x_m: -1.5, y_m: 2.6}, {x_m: 15.5, y_m: 2.5}]}
        - {id: 4, behaviour: social_force, x_m: 7.7, y_m: -5.0, loop: true,
           waypoints: [{x_m: 7.8, y_m: -5.5}, {x_m: 5.3, y_m: 5.5}]}
        - {id: 5, behaviour: social_force, x_m: 5.2, y_m: -0.6, loop: true,
           waypoints: [{x_m: -1.5, y_m: -3.6}, {x_m: 15.5, y_m: 4.0}]}
  medium:
    description: 8 walkers (0.04 people/m^2)
    set:
      scene.people.people:
        - {id: 1, behaviour: path, x_m: 2.0, y_m: 0.0, start_s: 2.0,
           waypoints: [{x_m: 8.0, y_m: 0.0, speed_mps: 0.8}, {x_m: 12.0, y_m: 2.5, speed_mps: 0.8, stop_s: 30.0}]}
        - {id: 2, behaviour: social_force, x_m: 5.4, y_m: -0.5, loop: true,
           waypoints: [{x_m: 4.7, y_m: 5.5}, {x_m: 6.0, y_m: -5.5}]}
        - {id: 3, behaviour: social_force, x_m: 11.6, y_m: 1.4, loop: true,
           waypoints: [{x_m: 15.5, y_m: 1.5}, {x_m: -1.5, y_m: 1.3}]}
        - {id: 4, behaviour: social_force, x_m: 13.8, y_m: -5.0, loop: true,
           waypoints: [{x_m: 13.6, y_m: 5.5}, {x_m: 13.8, y_m: -5.5}]}
        - {id: 5, behaviour: social_force, x_m: 10.4, y_m: -3.7, loop: true,
           waypoints: [{x_m: -1.5, y_m: -2.9}, {x_m: 15.5, y_m: -4.0}]}
        - {id: 6, behaviour: social_force, x_m: 8.9, y_m: -0.5, loop: true,
           waypoints: [{x_m: 5.8, y_m: -5.5}, {x_m: 12.7, y_m: 5.5}]}
        - {id: 7, behaviour: social_force, x_m: 1.2, y_m: -3.0, loop: true,
           waypoints: [{x_m: -1.5, y_m: -3.5}, {x_m: 15.5, y_m: -0.5}]}
        - {id: 8, behaviour: social_force, x_m: 3.9, y_m: 5.1, loop: true,
           waypoints: [{x_m: 3.0, y_m: -5.5}, {x_m: 3.9, y_m: 5.5}]}
        - {id: 9, behaviour: social_force, x_m: 6.4, y_m: 1.3, loop: true,
           waypoints: [{x_m: -1.5, y_m: 2.5}, {x_m: 15.5, y_m: -0.0}]}
  dense:
    description: 14 walkers (0.065 people/m^2)
    set:
      scene.people.people:
        - {id: 1, behaviour: path, x_m: 2.0, y_m: 0.0, start_s: 2.0,
           waypoints: [{x_m: 8.0, y_m: 0.0, speed_mps: 0.8}, {x_m: 12.0, y_m: 2.5, speed_mps: 0.8, stop_s: 30.0}]}
        - {id: 2, behaviour: social_force, x_m: 8.7, y_m: -1.4, loop: true,
           waypoints: [{x_m: 2.9, y_m: 5.5}, {x_m: 12.1, y_m: -5.5}]}
        - {id: 3, behaviour: social_force, x_m: 13.9, y_m: 0.4, loop: true,
           waypoints: [{x_m: -1.5, y_m: -3.1}, {x_m: 15.5, y_m: 0.8}]}
        - {id: 4, behaviour: social_force, x_m: 6.8, y_m: -0.7, loop: true,
           waypoints: [{x_m: 11.5, y_m: 5.5}, {x_m: 3.2, y_m: -5.5}]}
        - {id: 5, behaviour: social_force, x_m: 9.0, y_m: -1.2, loop: true,
           waypoints: [{x_m: 15.5, y_m: -0.7}, {x_m: -1.5, y_m: -2.0}]}
        - {id: 6, behaviour: social_force, x_m: 2.7, y_m: 3.7, loop: true,
           waypoints: [{x_m: 3.3, y_m: -5.5}, {x_m: 2.6, y_m: 5.5}]}
        - {id: 7, behaviour: social_force, x_m: 7.3, y_m: 1.9, loop: true,
           waypoints: [{x_m: -1.5, y_m: 2.6}, {x_m: 15.5, y_m: 1.2}]}
        - {id: 8, behaviour: social_force, x_m: 5.8, y_m: -2.3, loop: true,
           waypoints: [{x_m: 5.5, y_m: -5.5}, {x_m: 6.7, y_m: 5.5}]}
        - {id: 9, behaviour: social_force, x_m: 6.1, y_m: -1.4, loop: true,
           waypoints: [{x_m: 15.5, y_m: -1.3}, {x_m: -1.5, y_m: -1.4}]}
        - {id: 10, behaviour: social_force, x_m: 6.9, y_m: 1.9, loop: true,
           waypoints: [{x_m: 6.1, y_m: 5.5}, {x_m: 8.6, y_m: -5.5}]}
        - {id: 11, behaviour: social_force, x_m: 6.7, y_m: -0.9, loop: true,
           waypoints: [{x_m: -1.5, y_m: 0.2}, {x_m: 15.5, y_m: -2.1}]}
        - {id: 12, behaviour: social_force, x_m: 5.1, y_m: 0.4, loop: true,
           waypoints: [{x_m: 8.8, y_m: -5.5}, {x_m: 1.8, y_m: 5.5}]}
        - {id: 13, behaviour: social_force, x_m: 6.3, y_m: -0.7, loop: true,
           waypoints: [{x_m: -1.5, y_m: -0.6}, {x_m: 15.5, y_m: -0.8}]}
        - {id: 14, behaviour: social_force, x_m: 7.2, y_m: -5.2, loop: true,
           waypoints: [{x_m: 7.4, y_m: -5.5}, {x_m: 3.2, y_m: 5.5}]}
        - {id: 15, behaviour: social_force, x_m: 7.6, y_m: -2.1, loop: true,
           waypoints: [{x_m: 15.5, y_m: -0.7}, {x_m: -1.5, y_m: -3.7}]}
  crowded:
    description: 22 walkers (0.10 people/m^2)
    set:
      scene.people.people:
        - {id: 1, behaviour: path, x_m: 2.0, y_m: 0.0, start_s: 2.0,
           waypoints: [{x_m: 8.0, y_m: 0.0, speed_mps: 0.8}, {x_m: 12.0, y_m: 2.5, speed_mps: 0.8, stop_s: 30.0}]}
        - {id: 2, behaviour: social_force, x_m: 2.0, y_m: 0.5, loop: true,
           waypoints: [{x_m: 1.7, y_m: -5.5}, {x_m: 2.2, y_m: 5.5}]}
        - {id: 3, behaviour: social_force, x_m: 5.9, y_m: 1.7, loop: true,
           waypoints: [{x_m: 15.5, y_m: 3.9}, {x_m: -1.5, y_m: -0.1}]}
        - {id: 4, behaviour: social_force, x_m: 6.9, y_m: 4.4, loop: true,
           waypoints: [{x_m: 6.8, y_m: 5.5}, {x_m: 7.5, y_m: -5.5}]}
        - {id: 5, behaviour: social_force, x_m: -1.2, y_m: -0.56, loop: true,
           waypoints: [{x_m: -1.5, y_m: -0.6}, {x_m: 15.5, y_m: 1.6}]}
        - {id: 6, behaviour: social_force, x_m: 3.7, y_m: 2.1, loop: true,
           waypoints: [{x_m: 4.1, y_m: 5.5}, {x_m: 3.0, y_m: -5.5}]}
        - {id: 7, behaviour: social_force, x_m: 7.4, y_m: 0.9, loop: true,
           waypoints: [{x_m: -1.5, y_m: 0.7}, {x_m: 15.5, y_m: 1.1}]}
        - {id: 8, behaviour: social_force, x_m: 11.8, y_m: -3.9, loop: true,
           waypoints: [{x_m: 11.5, y_m: -5.5}, {x_m: 13.5, y_m: 5.5}]}
        - {id: 9, behaviour: social_force, x_m: 14.0, y_m: 1.9, loop: true,
           waypoints: [{x_m: 15.5, y_m: 1.7}, {x_m: -1.5, y_m: 3.1}]}
        - {id: 10, behaviour: social_force, x_m: 11.7, y_m: -2.4, loop: true,
           waypoints: [{x_m: 13.5, y_m: 5.5}, {x_m: 11.0, y_m: -5.5}]}
        - {id: 11, behaviour: social_force, x_m: -0.1, y_m: -2.5, loop: true,
           waypoints: [{x_m: -1.5, y_m: -2.9}, {x_m: 15.5, y_m: 1.4}]}
        - {id: 12, behaviour: social_force, x_m: 5.1, y_m: 3.4, loop: true,
           waypoints: [{x_m: 3.5, y_m: -5.5}, {x_m: 5.5, y_m: 5.5}]}
        - {id: 13, behaviour: social_force, x_m: 0.4, y_m: -3.1, loop: true,
           waypoints: [{x_m: -1.5, y_m: -3.2}, {x_m: 15.5, y_m: -2.3}]}
        - {id: 14, behaviour: social_force, x_m: 8.9, y_m: 0.2, loop: true,
           waypoints: [{x_m: 10.7, y_m: 5.5}, {x_m: 7.0, y_m: -5.5}]}
        - {id: 15, behaviour: social_force, x_m: 11.0, y_m: -0.1, loop: true,
           waypoints: [{x_m: -1.5, y_m: 1.3}, {x_m: 15.5, y_m: -0.6}]}
        - {id: 16, behaviour: social_force, x_m: 6.5, y_m: -3.2, loop: true,
           waypoints: [{x_m: 9.2, y_m: 5.5}, {x_m: 5.7, y_m: -5.5}]}
        - {id: 17, behaviour: social_force, x_m: 4.4, y_m: 2.3, loop: true,
           waypoints: [{x_m: -1.5, y_m: 3.0}, {x_m: 15.5, y_m: 0.9}]}
        - {id: 18, behaviour: social_force, x_m: 6.3, y_m: 4.9, loop: true,
           waypoints: [{x_m: 1.9, y_m: -5.5}, {x_m: 6.5, y_m: 5.5}]}
        - {id: 19, behaviour: social_force, x_m: 4.8, y_m: -0.9, loop: true,
           waypoints: [{x_m: -1.5, y_m: -0.3}, {x_m: 15.5, y_m: -2.0}]}
        - {id: 20, behaviour: social_force, x_m: 7.4, y_m: 0.1, loop: true,
           waypoints: [{x_m: 10.0, y_m: 5.5}, {x_m: 4.7, y_m: -5.5}]}
        - {id: 21, behaviour: social_force, x_m: 10.9, y_m: -1.5, loop: true,
           waypoints: [{x_m: 15.5, y_m: -1.9}, {x_m: -1.5, y_m: -0.5}]}
        - {id: 22, behaviour: social_force, x_m: 7.0, y_m: 0.2, loop: true,
           waypoints: [{x_m: 7.3, y_m: -5.5}, {x_m: 6.8, y_m: 5.5}]}
        - {id: 23, behaviour: social_force, x_m: 8.6, y_m: 1.6, loop: true,
           waypoints: [{x_m: -1.5, y_m: 1.8}, {x_m: 15.5, y_m: 1.5}]}

scene:
  duration_s: 30
  geometry:
    ground: true
  people:
    leader_id: 1
  robot: {x_m: 0.0, y_m: 0.0, yaw_deg: 0.0}
  aoa:
    rf:
      noise: {mode: link_budget}

pipeline:
  tracker: {type: oracle_leader}
  follow:
    type: paper
    paper: {distance_m: 1.5, angle_deg: 180}
  rates: {tracker_hz: 10, planner_hz: 50}

output:
  write_logs: true
