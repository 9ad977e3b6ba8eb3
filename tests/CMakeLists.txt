# One gtest executable per library folder, mirroring the source tree.
find_package(GTest REQUIRED)
include(GoogleTest)
foreach(area algorithms/core algorithms/aoa baselines/aoa datasets/sim datasets/recorded metrics experiments reports)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
