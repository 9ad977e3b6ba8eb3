# libFuzzer targets, one per reader (LEASH_FUZZ=ON, clang only). Every tests/fuzz/fuzz_<name>.cc
# becomes the executable <build>/fuzz/fuzz_<name>; tests/fuzz/seeds/<name>.txt lists its seed files
# (paths relative to the repository root, shell globs allowed, one per line, '#' comments).
# scripts/fuzz.sh runs each target for a set time; README.md there says how to reproduce a finding.
file(GLOB LEASH_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cc)
foreach(src ${LEASH_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE leash::experiments leash::recorded leash::metrics leash::core
                                         nlohmann_json::nlohmann_json)
  # Targets read fixed partner files (the shipped SigMF data, the seed episode) from the source tree.
  target_compile_definitions(${name} PRIVATE LEASH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  leash_target_properties(${name})
endforeach()
