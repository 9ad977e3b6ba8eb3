# leash_baselines_tracking: leader trackers the paper is compared against (beacon-only, as the related work;
# nearest-person, vision and LiDAR without the beacon).
leash_add_library(baselines_tracking
  SOURCES
    src/beacon_only.cc
    src/nearest_person.cc
  PUBLIC_DEPS leash::tracking leash::aoa leash::perception)
