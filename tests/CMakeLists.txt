# One gtest executable per library folder, mirroring the source tree.
find_package(GTest REQUIRED)
include(GoogleTest)
# One precompiled gtest header that every gtest executable reuses (leash_add_test): gtest.h alone takes
# about 2 s of compiler time in each of the ~70 test sources. Only gtest, which every test source
# includes anyway, so a source's own includes stay as honest as without it. Not in a unity build, whose
# batches parse it once each; GCC only, whose precompiled header serves sources whose targets add their
# own -D definitions (clang rejects such a mismatch).
if(NOT CMAKE_UNITY_BUILD AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_library(leash_test_pch OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/support/pch_anchor.cc)
  target_link_libraries(leash_test_pch PRIVATE GTest::gtest)
  leash_target_properties(leash_test_pch)
  target_compile_options(leash_test_pch PRIVATE -O1)
  target_precompile_headers(leash_test_pch PRIVATE <gtest/gtest.h>)
  # -fPIC, as every source of the executables that reuse it (leash_add_test): a precompiled header serves
  # only sources compiled with the same code model, and PCL's usage requirements add -fPIC to some.
  set_target_properties(leash_test_pch PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()
foreach(area algorithms/core algorithms/aoa algorithms/mapping algorithms/perception algorithms/pipeline algorithms/tracking algorithms/navigation baselines/aoa
             baselines/tracking baselines/navigation datasets/sim datasets/recorded metrics experiments reports
             scripts cli install)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
