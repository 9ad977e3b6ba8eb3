leash_add_test(test_tracking SOURCES test_fusion_tracker.cc test_lidar_walls.cc DEPS leash::tracking leash::fixtures)
