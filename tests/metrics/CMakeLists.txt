leash_add_test(test_metrics
  SOURCES test_seed_stats.cc test_aoa_metrics.cc test_crb.cc test_registry.cc test_runtime_metrics.cc
          test_scene_metrics.cc test_follow_metrics.cc test_tracking_metrics.cc
  DEPS leash::metrics leash::sim)
