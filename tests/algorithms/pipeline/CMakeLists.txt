leash_add_test(test_pipeline SOURCES test_oracles.cc DEPS leash::pipeline)
