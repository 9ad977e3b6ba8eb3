# leash_navigation: the follow set-point, the local planner interface, and the paper's RMP planner (the RMP
# algebra, its four policies, the obstacle and people sources it reads).
leash_add_library(navigation
  SOURCES
    src/clearance_guard.cc
    src/footprint_contact.cc
    src/lidar_people.cc
    src/local_planner.cc
    src/map_sources.cc
    src/obstacle_source.cc
    src/rmp.cc
    src/rmp_planner.cc
    src/rmp_policies.cc
    src/set_point.cc
  PUBLIC_DEPS leash::core leash::tracking leash::mapping)
