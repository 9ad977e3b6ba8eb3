leash_add_test(test_experiments
  SOURCES test_params_io.cc test_spec.cc test_cli.cc
  DEPS leash::experiments)
add_dependencies(test_experiments leash)
target_compile_definitions(test_experiments PRIVATE LEASH_EXE="$<TARGET_FILE:leash>")
