leash_add_test(test_sim SOURCES test_rf_params.cc test_rf_simulator.cc DEPS leash::sim)
leash_add_test(test_sim_world SOURCES test_sim_world.cc DEPS leash::sim leash::experiments)
