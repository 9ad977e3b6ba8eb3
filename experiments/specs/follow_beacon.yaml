# The related work's leader following (Fang et al. 2010, Afghani et al. 2013): an RF bearing to the
# leader's beacon, a range from a distance sensor, and a controller that turns towards the leader and holds
# the distance, with no obstacle avoidance and no identity. The paper exists because of where this fails:
# it walks into whatever stands between the robot and the leader.
#
# Variants (the same follower, fed differently):
#   beacon_only      the beacon-only tracker (AoA bearing + LiDAR sector range) and follower;
#   oracle_straight  the same follower fed the true leader (oracle_leader): its failures are the missing
#                    avoidance, not the AoA error.
# The tracker's estimator is plain MUSIC: with the beacon carried at 1.0 m and the array at 0.7 m, the
# leader at following distance is 10-30 deg above the array plane, where the paper's phase-mode estimator
# breaks (see the closing note of the pipeline issue and experiments/specs/aoa_paper.yaml); the AoA metrics
# of every case (aoa_in_gate_rate, aoa_abs_error_*) show what the bearing was worth.
experiment: follow_beacon
kind: follow
description: >-
  Beacon-only leader following (the related work) in open space, the paper's obstacle course with and
  without a bystander, around a corner and in a furnished room with passers-by; the same follower fed the
  true leader beside it.
seeds: {start: 1, count: 20}

variants:
  beacon_only:
    description: beacon-only tracker (plain MUSIC bearing + LiDAR sector range) and the no-avoidance follower
    set: {pipeline.tracker.type: beacon_only, pipeline.planner.type: beacon_only}
  beacon_only_candidates:
    description: the beacon-only tracker fed the combined candidates estimator (azel_music + the paper's method)
    set: {pipeline.tracker.type: beacon_only, pipeline.planner.type: beacon_only,
          pipeline.tracker.beacon_only.estimator.type: candidates}
  beacon_only_continuity:
    description: >-
      beacon_only whose tracker keeps a bearing candidate within 30 deg of its filtered bearing when the
      first jumps away (for at most 2 cycles in a row); plain MUSIC's candidates are its spectrum's peaks
    set: {pipeline.tracker.type: beacon_only, pipeline.planner.type: beacon_only,
          pipeline.tracker.beacon_only.candidate_continuity_deg: 30}
  beacon_only_candidates_continuity:
    description: beacon_only_candidates with the same candidate continuity rule
    set: {pipeline.tracker.type: beacon_only, pipeline.planner.type: beacon_only,
          pipeline.tracker.beacon_only.estimator.type: candidates,
          pipeline.tracker.beacon_only.candidate_continuity_deg: 30}
  oracle_straight:
    description: the same no-avoidance follower fed the true leader (oracle_leader)
    set: {pipeline.tracker.type: oracle_leader, pipeline.planner.type: beacon_only}

cases:
  open_field:
    description: open space, the leader walks a loop with turns and two stops
    set: {scene_file: scenes/open_field.yaml}
  obstacle_course:
    description: the paper's obstacle course, the leader walks between two chairs
    set: {scene_file: scenes/obstacle_course.yaml}
  obstacle_course_blocked:
    description: the obstacle course with a bystander stepping into the robot's way
    set: {scene_file: scenes/obstacle_course.yaml, scene_case: blocked}
  corner:
    description: the leader walks around a 2 m block, the line from the robot to the leader cuts it
    set: {scene_file: scenes/corner.yaml}
  indoor_passersby:
    description: the furnished room with ten people (a crosser, a blocker, passers-by)
    set: {scene_file: scenes/indoor_passersby.yaml}

pipeline:
  follow:
    type: paper
    paper: {distance_m: 1.5, angle_deg: 180}
  rates: {tracker_hz: 10, planner_hz: 50}

output:
  write_logs: true
