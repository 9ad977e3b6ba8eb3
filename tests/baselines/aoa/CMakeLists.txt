leash_add_test(test_baselines_aoa
  SOURCES
    ../../algorithms/aoa/synth.cc
    test_classic_estimators.cc
  DEPS leash::baselines_aoa)
target_include_directories(test_baselines_aoa PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../algorithms/aoa)
