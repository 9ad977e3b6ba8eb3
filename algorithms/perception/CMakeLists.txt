# leash_perception: the paper's sensor fusion (person boxes against the AoA bearing, the box's frustum in
# the LiDAR scan, large planes removed by RANSAC, the first large mass by Euclidean clustering) and the
# cloud operations the tracker reuses; people in a planar (2D) laser scan. PCL is linked privately: no PCL
# type in the public headers.
find_package(PCL 1.13 REQUIRED COMPONENTS common sample_consensus segmentation kdtree search)
leash_add_library(perception
  SOURCES
    src/cloud_ops.cc
    src/fusion.cc
    src/planar_people.cc
    src/pose_history.cc
  PUBLIC_DEPS leash::core
  PRIVATE_DEPS pcl_common pcl_sample_consensus pcl_segmentation pcl_kdtree pcl_search)
target_include_directories(leash_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
