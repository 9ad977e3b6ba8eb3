# leash_baselines_navigation: local planners the paper is compared against (the beacon-only follower).
leash_add_library(baselines_navigation
  SOURCES
    src/beacon_follower.cc
  PUBLIC_DEPS leash::navigation)
