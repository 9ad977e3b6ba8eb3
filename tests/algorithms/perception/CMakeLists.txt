leash_add_test(test_perception SOURCES test_fusion.cc test_planar_people.cc DEPS leash::perception leash::fixtures pcl_io pcl_common)
target_include_directories(test_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
