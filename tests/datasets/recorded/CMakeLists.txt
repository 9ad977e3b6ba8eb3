leash_add_test(test_recorded SOURCES test_sigmf.cc DEPS leash::recorded)

# Readers for real recordings (ETH/UCY trajectories, ROS1 bags); the real files come from
# ../shared/datasets and the tests skip with a message when it is absent.
leash_add_test(test_recorded_real SOURCES test_ethucy.cc test_ros1_bag.cc DEPS leash::recorded)
if(TARGET leash::ros1_deps)
  # The round-trip test writes its own bags with the bag library.
  target_link_libraries(test_recorded_real PRIVATE leash::ros1_deps)
  target_compile_definitions(test_recorded_real PRIVATE LEASH_TEST_WRITE_BAGS)
endif()

# Recorded episodes: writer -> RecordedEpisode round trip, error messages, fuzzed files.
leash_add_test(test_recorded_episode SOURCES test_episode.cc DEPS leash::recorded nlohmann_json::nlohmann_json)

# ROS1 bag -> episode import (the real bag from ../shared, skipped when absent; bags the test writes).
leash_add_test(test_recorded_ros1_import SOURCES test_ros1_import.cc DEPS leash::recorded)
if(TARGET leash::ros1_deps)
  target_link_libraries(test_recorded_ros1_import PRIVATE leash::ros1_deps)
  target_compile_definitions(test_recorded_ros1_import PRIVATE LEASH_TEST_WRITE_BAGS)
endif()

# Hostile input through the `leash` command: every reproducer of reproducers/ (README.md there) and
# generated empty / garbage / folder / missing inputs per reader end in exit 2 naming the file.
add_test(NAME recorded.hostile_input_cli
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_reproducers_cli.py $<TARGET_FILE:leash> ${PROJECT_SOURCE_DIR})
set_tests_properties(recorded.hostile_input_cli PROPERTIES TIMEOUT 600)
