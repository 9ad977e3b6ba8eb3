# leash_baselines_navigation: local planners the paper is compared against (the beacon-only follower, the
# OMPL sampling planner). OMPL and FCL are private: no header of this library includes them.
find_package(ompl REQUIRED)
leash_add_library(baselines_navigation
  SOURCES
    src/beacon_follower.cc
    src/ompl_planner.cc
  PUBLIC_DEPS leash::navigation
  PRIVATE_DEPS ${OMPL_LIBRARIES} fcl)
target_include_directories(leash_baselines_navigation SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
