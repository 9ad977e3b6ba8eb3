# The installed CMake package: install this build to a temporary prefix, build examples/custom_planner
# out of tree against it (with the compiler of this build, warnings as errors) and run the example's
# spec with its planner. Label `install`; ~10 s of compiling in Release on an idle 2-core machine.
# The libraries (leash_add_library) the package must export, as NAME=HEADER_DIR.
get_property(_leash_libraries GLOBAL PROPERTY LEASH_LIBRARIES)
string(REPLACE ";" "," _leash_libraries "${_leash_libraries}")
add_test(NAME install.custom_planner_example
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_custom_planner_example.py
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER} "${_leash_libraries}"
                 "${CMAKE_CXX_COMPILER_LAUNCHER}")
set_tests_properties(install.custom_planner_example PROPERTIES TIMEOUT 600 LABELS install)
