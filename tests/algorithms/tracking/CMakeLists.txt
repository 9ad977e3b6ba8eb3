leash_add_test(test_tracking SOURCES test_fusion_tracker.cc DEPS leash::tracking)
