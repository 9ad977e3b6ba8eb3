# The paper's obstacle course (Results / Leader Following, "Environment with Obstacles"): two chairs 2 m
# apart (centres) in an open field, their legs 2.5 cm thick; the leader walks between them and on. Every
# planner is fed the true leader (oracle_leader), so the differences are the planners' alone.
#
# Variants (the same tracker, set-point and seeds):
#   rmp          the paper's planner: RMPs on the multi-resolution map fused from the four depth images,
#                people from the detections lifted to 3D boxes;
#   rmp_flat     the same with the map's single-resolution query (every 0.1 m cell within 3 m);
#   beacon_only  the related work's follower: turn to the leader and hold the distance, no avoidance;
#   ompl         the sampling baseline: OMPL RRTConnect in SE(2) with FCL footprint checks on the same map
#                and people boxes, replanned at 5 Hz, followed by pure pursuit.
#
#   leash run experiments/specs/nav_obstacle_course.yaml --jobs 2
experiment: nav_obstacle_course
kind: follow
description: >-
  Leader following through the paper's obstacle course (two chairs, the leader walks between them), and a
  case where the leader turns around a chair so that the straight line to the follow point cuts it; RMP,
  its flat-map ablation, the no-avoidance follower and the OMPL baseline on the same seeds.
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
  between_chairs:
    description: the leader walks between the two chairs and 6 m on, stops, comes back part way
    set: {scene_file: scenes/obstacle_course.yaml}
  around_chair:
    description: >-
      the leader passes between the chairs, turns around the left one (centre (5, 1)) and walks back above
      it, so the line from the robot to its follow point crosses the chair
    set:
      scene_file: scenes/obstacle_course.yaml
      scene.people.people:
        - {id: 1, behaviour: path, x_m: 2.0, y_m: 0.0, start_s: 2.0,
           waypoints: [{x_m: 4.5, y_m: 0.1, speed_mps: 0.8}, {x_m: 5.7, y_m: 0.3, speed_mps: 0.6},
                       {x_m: 5.8, y_m: 1.8, speed_mps: 0.6}, {x_m: 4.3, y_m: 1.9, speed_mps: 0.6},
                       {x_m: 2.5, y_m: 2.0, speed_mps: 0.8, stop_s: 10.0}]}

pipeline:
  tracker: {type: oracle_leader}
  follow:
    type: paper
    paper: {distance_m: 1.5, angle_deg: 180}
  rates: {tracker_hz: 10, planner_hz: 50}

output:
  write_logs: true
