leash_add_test(test_core SOURCES test_rng.cc test_params.cc test_angles.cc DEPS leash::core)
