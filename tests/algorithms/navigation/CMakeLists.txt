leash_add_test(test_navigation
  SOURCES test_set_point.cc test_rmp.cc test_footprint_contact.cc test_clearance_guard.cc test_rmp_policies.cc test_rmp_planner.cc test_map_sources.cc test_lidar_people.cc
          ../mapping/synthetic_scene.cc
  DEPS leash::navigation leash::sim)
target_include_directories(test_navigation PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../mapping)
