leash_add_test(test_navigation
  SOURCES test_set_point.cc test_rmp.cc test_footprint_contact.cc test_rmp_policies.cc test_rmp_planner.cc
  DEPS leash::navigation leash::sim)
