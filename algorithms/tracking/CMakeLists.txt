# leash_tracking: the leader tracker interface and the paper's fusion tracker (constant-velocity EKF in O,
# selection through the perception library's AoA-gated fusion, KD-tree association of the leader's points).
leash_add_library(tracking
  SOURCES
    src/cv_filter.cc
    src/fusion_tracker.cc
    src/leader_tracker.cc
    src/lidar_walls.cc
  PUBLIC_DEPS leash::core leash::aoa leash::perception)
