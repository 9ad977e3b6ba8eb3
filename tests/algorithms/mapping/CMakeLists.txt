leash_add_test(test_mapping
  SOURCES
    synthetic_scene.cc
    test_map_params.cc
    test_occupancy_map.cc
    test_person_boxes.cc
  DEPS leash::mapping)
