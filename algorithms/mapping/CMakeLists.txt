# leash_mapping: the multi-resolution occupancy map (hashed blocks of summarised trees, projective
# depth integration with people removed, multi-resolution and flat obstacle queries) and people's 3D
# boxes from 2D detections.
leash_add_library(mapping
  SOURCES
    src/depth_pyramid.cc
    src/occupancy_map.cc
    src/person_boxes.cc
  PUBLIC_DEPS leash::core)
