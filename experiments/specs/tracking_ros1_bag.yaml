# The paper's tracker open loop on a real recording (issue 9, item 6): the 126 s ROS1 bag of a stationary
# robot's 2D laser with people walking past (../shared/datasets/ros1_laser_people, angusleigh/leg_tracker's
# demo data: /scan, sensor_msgs/LaserScan, 512 beams over 180 deg, 5.6 m range, 10 Hz; no camera, no
# beacon, no odometry, no truth). Each run imports the bag as `leash import-ros1` does (source.type
# ros1_bag; `leash import-ros1 BAG --out DIR` and source.type recorded with source.path DIR give the same
# run) and replays it through the follow pipeline.
#
# Without a camera the leader hypotheses come from the scan itself (select_from_scan: the people of a
# planar scan, perception::extractPlanarPeople: range gate, PCL Euclidean clusters in the scan plane,
# leg-sized clusters paired into people); without a beacon there is no AoA gate or monitor, so the first
# lock takes the nearest person of two consistent scans (init_min_speed_mps could demand that they moved),
# and after a track is lost the next person starts a new one. The robot stands still (the set-point and planner run, their commands are not
# applied). What is measured without truth: the tracks (runs/<case>/<variant>/<seed>/tracks.csv, in the
# laser's frame: time, track id, x, y, vx, vy), track_count, track_length_mean_s / _max_s,
# track_path_max_m, locked_time_rate, and the tracker's time per update (runtime_tracker_*_ms);
# `leash report` draws the tracks over the scans (scan_points.csv). The recording is deterministic: one
# seed. Needs ../shared/datasets (not shipped with leash). algorithms/tracking/README.md gives the numbers.
#
#   leash run experiments/specs/tracking_ros1_bag.yaml --out results/tracking_ros1_bag && leash report results/tracking_ros1_bag
experiment: tracking_ros1_bag
kind: follow
description: >-
  The paper's tracker open loop on the real ROS1 laser bag (2D LaserScan, people walking past a
  stationary robot; no camera, beacon or truth): people from the planar scan, the first moving person
  locked, and the tracks it keeps.
seeds: {start: 1, count: 1}

variants:
  paper:
    description: the paper's tracker (KD-tree point association, constant-velocity EKF), selecting from the scan's people
    set: {pipeline.tracker.type: paper}

cases:
  laser_people:
    description: the whole bag, 126 s
    set: {}

# A recording does not use the scene; the default scene has no leader, so its AoA sensor is off to validate.
scene: {aoa: {enabled: false}}

source:
  type: ros1_bag
  path: ../../../shared/datasets/ros1_laser_people/demo_stationary_simple_environment.bag

pipeline:
  tracker:
    type: paper
    paper:
      select_from_scan: true
      # people walk within 4 m of the scanner; the room's far wall at 5.4 m flickers into person-sized
      # pieces (with 8 m and init_min_speed_mps 0.2 the first lock took it for the whole bag)
      scan_people: {max_range_m: 5.0}
      # every point of a planar scan lies in one plane, which RANSAC would take for the floor
      planes: {max_planes: 0}
      # two legs at 3 m are 10-15 returns at 0.35 deg; the returns lie on the legs' fronts, 5 cm before their axes
      min_points: 3
      surface_to_centre_m: 0.05
      # a person who leaves the field of view is given up after 1 s, not extrapolated for 4 s
      max_coast_s: 1.0
  follow: {type: paper}
  planner: {type: beacon_only}
  rates: {tracker_hz: 10, planner_hz: 10}

output:
  write_logs: true
  scan_points_period_s: 0.5
