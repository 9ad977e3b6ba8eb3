leash_add_test(test_experiments
  SOURCES test_params_io.cc test_spec.cc test_cli.cc test_scene.cc test_process.cc test_runner.cc test_kind_metrics.cc
          test_components.cc test_follow.cc test_tracking_follow.cc test_closed_loop.cc
  DEPS leash::experiments leash::sim leash::recorded)
add_dependencies(test_experiments leash)
target_compile_definitions(test_experiments PRIVATE LEASH_EXE="$<TARGET_FILE:leash>")
add_test(NAME experiments.shipped_specs_schema
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_shipped_specs.py $<TARGET_FILE:leash> ${PROJECT_SOURCE_DIR})
# Label `specs`: every shipped spec end to end (reduced), in the Release step only; under the sanitizers every
# registered component runs in TruthScrub.* and the kinds' own tests instead (scripts/test.sh).
set_tests_properties(experiments.shipped_specs_schema PROPERTIES LABELS specs)
add_test(NAME experiments.paper_claims
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_paper_claims.py $<TARGET_FILE:leash> ${PROJECT_SOURCE_DIR})
set_tests_properties(experiments.paper_claims PROPERTIES TIMEOUT 1800 LABELS long)
add_test(NAME experiments.merge
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_merge.py $<TARGET_FILE:leash> ${PROJECT_SOURCE_DIR})
set_tests_properties(experiments.merge PROPERTIES TIMEOUT 120)
add_test(NAME experiments.export_ompl
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_export_ompl.py $<TARGET_FILE:leash> ${PROJECT_SOURCE_DIR})
set_tests_properties(experiments.export_ompl PROPERTIES TIMEOUT 120)
leash_add_test(test_gate
  SOURCES test_gate_stats.cc test_gate.cc
  DEPS leash::experiments)
# The paper's tracker open loop on the first 20 s of the real ROS1 laser bag (skips without ../shared).
add_test(NAME experiments.tracking_ros1_bag
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_tracking_ros1_bag.py $<TARGET_FILE:leash> ${PROJECT_SOURCE_DIR}
          ${LEASH_SHARED_DIR})
set_tests_properties(experiments.tracking_ros1_bag PROPERTIES TIMEOUT 120)
