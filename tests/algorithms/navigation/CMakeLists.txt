leash_add_test(test_navigation SOURCES test_set_point.cc DEPS leash::navigation)
