# The paper's full closed loop (Results / Leader Following): the fusion tracker (`paper`: AoA-gated person
# box, LiDAR cluster, EKF, AoA divergence check) feeding the follow set point and the RMP planner (`rmp`:
# RMPs on the multi-resolution map of the four depth images, people as 3D boxes), both on what the
# simulated sensors deliver, in the scenes the paper's experiments describe as far as the shipped scenes
# hold them:
#   between_chairs    "Environment with Obstacles": two chairs with 2.5 cm legs, the leader walks between them
#   blocked           the same, "while having someone else block the robot's path" (a bystander steps into
#                     the robot's way at 8 s and stays in front of it)
#   leader_selection  "Leader Selection": three people side by side, the leader (middle) walks around the one
#                     on its left (temporarily hidden) and away; the robot passes the other person
#   crossing          a passer-by zigzags between the leader and the robot five times (open field)
#   indoor_passersby  "Dynamic Indoor Scenes": the furnished room, a crosser between leader and robot, a
#                     blocker, seven social-force passers-by
#
# Variants (the same scenes and seeds; each changes only the components named):
#   paper        the paper's tracker + the RMP planner (the paper's pipeline)
#   paper_ompl   the paper's tracker + the OMPL/FCL sampling baseline (RRTConnect, replanned at 5 Hz)
#   no_aoa       the tracker without the AoA check after its first lock + rmp (ablation)
#   beacon_only  the related work: beacon-only tracker (AoA bearing + LiDAR range) + beacon-only follower
#                (turn to the leader, hold the distance, no avoidance)
#   oracle       the true leader (oracle_leader) + rmp: the planner's upper bound with a perfect tracker
#
# Metrics: identity (leader_id_accuracy, wrong_lock_events, wrong_lock_time_s, leader_pos_rmse_m) and
# navigation (collisions_static, collisions_people, success, follow_distance_error_mean_m,
# min_clearance_static_m, min_clearance_people_m, intimate_time_s); results and the command in
# docs/closed_loop.md. The report (`leash report DIR`) draws per case the closed-loop figure: leader and
# robot paths, obstacles, people, the tracker's estimates marked by whom they were on.
#
#   nice -n 10 leash run experiments/specs/paper_closed_loop.yaml --jobs 1 --out DIR && leash report DIR
experiment: paper_closed_loop
kind: follow
description: >-
  The paper's pipeline in closed loop (fusion tracker + RMP planner) through the obstacle course, the
  blocked obstacle course, leader selection, a crossing passer-by and the indoor room with passers-by,
  beside the OMPL planner, the no-AoA ablation, the beacon-only related work and the true leader.
seeds: {start: 1, count: 10}

variants:
  paper:
    description: the paper's fusion tracker and RMP planner
    set: {pipeline.tracker.type: paper, pipeline.planner.type: rmp}
  paper_guard:
    description: the paper's fusion tracker and the RMP planner with leash's clearance guard (not in the paper; clearance_guard.h)
    set: {pipeline.tracker.type: paper, pipeline.planner.type: rmp, pipeline.planner.rmp.guard.enabled: true}
  paper_ompl:
    description: the paper's fusion tracker and the OMPL sampling baseline (RRTConnect in SE(2), FCL checks, pure pursuit)
    set: {pipeline.tracker.type: paper, pipeline.planner.type: ompl}
  no_aoa:
    description: the paper's tracker without the AoA check after its first lock, and the RMP planner
    set: {pipeline.tracker.type: no_aoa, pipeline.planner.type: rmp}
  beacon_only:
    description: the related work, the beacon-only tracker (plain MUSIC bearing + LiDAR range) and the no-avoidance follower
    set: {pipeline.tracker.type: beacon_only, pipeline.planner.type: beacon_only}
  oracle:
    description: the true leader (oracle_leader) and the RMP planner, the upper bound of a perfect tracker
    set: {pipeline.tracker.type: oracle_leader, pipeline.planner.type: rmp}

cases:
  between_chairs:
    description: the leader walks between two chairs (2.5 cm legs) and 6 m on, stops, comes back part way
    set: {scene_file: scenes/obstacle_course.yaml}
  blocked:
    description: the obstacle course with a bystander stepping into the robot's way at 8 s and staying in front of it
    set: {scene_file: scenes/obstacle_course.yaml, scene_case: blocked}
  leader_selection:
    description: three people side by side 3 m ahead; the leader (middle) walks around the one on its left and away
    set: {scene_file: scenes/leader_selection.yaml}
  crossing:
    description: >-
      open field, the leader walks away along x at 0.7 m/s; a passer-by zigzags across its path 0.6 m behind
      it (between it and the robot) every 4 s, five times
    set:
      scene_file: scenes/open_field.yaml
      scene.duration_s: 30
      scene.people.people:
        - {id: 1, behaviour: path, x_m: 3.0, y_m: 0.0, start_s: 2.0,
           waypoints: [{x_m: 20.0, y_m: 0.0, speed_mps: 0.7}]}
        - {id: 2, behaviour: path, x_m: 3.8, y_m: 2.0, start_s: 4.0,
           waypoints: [{x_m: 6.6, y_m: -2.0, speed_mps: 1.2207}, {x_m: 9.4, y_m: 2.0, speed_mps: 1.2207},
                       {x_m: 12.2, y_m: -2.0, speed_mps: 1.2207}, {x_m: 15.0, y_m: 2.0, speed_mps: 1.2207},
                       {x_m: 17.8, y_m: -2.0, speed_mps: 1.2207}, {x_m: 18.5, y_m: -4.0, speed_mps: 1.2}]}
  indoor_passersby:
    description: the furnished room with ten people (a crosser between leader and robot, a blocker, seven passers-by), 40 s
    set: {scene_file: scenes/indoor_passersby.yaml}

pipeline:
  follow:
    type: paper
    paper: {distance_m: 1.5, angle_deg: 180}
  rates: {tracker_hz: 10, planner_hz: 50}

output:
  write_logs: true
