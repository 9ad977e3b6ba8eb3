leash_add_test(test_navigation SOURCES test_set_point.cc test_rmp.cc DEPS leash::navigation)
