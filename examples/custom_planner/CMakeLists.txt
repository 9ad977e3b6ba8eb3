# A user's own leash component, built outside the leash tree against the installed package:
#   cmake --install <leash build> --prefix P
#   cmake -S examples/custom_planner -B build-example -DCMAKE_PREFIX_PATH=P
#   cmake --build build-example
#   build-example/leash_custom run examples/custom_planner/straight.yaml
# The planner lives in the static library custom_planner (with its registration, src/register.cc);
# leash_add_executable makes the `leash` command line with that library linked in whole.
cmake_minimum_required(VERSION 3.24)
project(custom_planner LANGUAGES CXX)

find_package(leash 0.1 REQUIRED)

add_library(custom_planner STATIC src/straight_planner.cc src/register.cc)
target_include_directories(custom_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(custom_planner PUBLIC leash::navigation leash::experiments)
target_compile_options(custom_planner PRIVATE -Wall -Wextra -Wpedantic)

leash_add_executable(leash_custom LIBRARIES custom_planner)
