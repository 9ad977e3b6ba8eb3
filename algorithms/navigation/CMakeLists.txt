# leash_navigation: the follow set-point and the local planner interface (and, with the navigation issue,
# the RMP algebra, policies and planner).
leash_add_library(navigation
  SOURCES
    src/local_planner.cc
    src/rmp.cc
    src/set_point.cc
  PUBLIC_DEPS leash::core leash::tracking)
