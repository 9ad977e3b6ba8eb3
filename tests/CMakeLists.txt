# One gtest executable per library folder, mirroring the source tree.
find_package(GTest REQUIRED)
include(GoogleTest)
foreach(area algorithms/core algorithms/aoa algorithms/mapping algorithms/perception algorithms/pipeline algorithms/tracking algorithms/navigation baselines/aoa
             baselines/tracking baselines/navigation datasets/sim datasets/recorded metrics experiments reports
             scripts cli install)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
