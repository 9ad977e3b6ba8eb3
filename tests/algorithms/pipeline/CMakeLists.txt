leash_add_test(test_pipeline SOURCES test_oracles.cc test_pipeline.cc DEPS leash::pipeline)
