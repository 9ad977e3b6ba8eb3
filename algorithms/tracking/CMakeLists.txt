# leash_tracking: the leader tracker interface (and, with the tracking issue, the paper's fusion EKF tracker).
leash_add_library(tracking
  SOURCES
    src/leader_tracker.cc
  PUBLIC_DEPS leash::core)
