leash_add_test(test_sim SOURCES test_rf_params.cc test_rf_simulator.cc DEPS leash::sim)
