# Shared target settings for every leash target: standard, warnings, sanitizers, fuzzing coverage.

# leash_target_properties(<target>): C++17, -Wall -Wextra -Wpedantic (and friends; the shadowing
# warning in each compiler's spelling), optional -Werror (LEASH_WERROR), ASan + UBSan with UB findings
# fatal (LEASH_SANITIZE), and libFuzzer's coverage instrumentation without its main (LEASH_FUZZ), so
# the fuzz targets of tests/fuzz see the branches of every leash library.
function(leash_target_properties target)
  target_compile_features(${target} PUBLIC cxx_std_17)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual
    $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>
    $<$<CXX_COMPILER_ID:Clang>:-Wshadow-uncaptured-local>
    $<$<BOOL:${LEASH_WERROR}>:-Werror>)
  if(LEASH_SANITIZE)
    # Line tables only: sanitizer reports name file:line at a fraction of full debug info's build time.
    # -O1 (after the build type's -O3, so it wins): ASan's recommended level, and it compiles faster;
    # the sanitizer build is CI's longest step.
    target_compile_options(${target} PRIVATE
      -O1 -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
      $<$<CXX_COMPILER_ID:Clang>:-gline-tables-only> $<$<CXX_COMPILER_ID:GNU>:-g1>)
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  endif()
  if(LEASH_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()

# leash_add_library(<name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...]):
# a static library leash_<name> with alias leash::<name>, public headers in ./include. It is installed
# (`cmake --install`) as lib/libleash_<name>.a with its headers under include/ and exported as
# leash::<name> in the package's export set (leashTargets, see LeashPackage.cmake).
function(leash_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(leash_${name} STATIC ${ARG_SOURCES})
  add_library(leash::${name} ALIAS leash_${name})
  set_target_properties(leash_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(leash_${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(leash_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  leash_target_properties(leash_${name})
  install(TARGETS leash_${name} EXPORT leashTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  # Every library as NAME=HEADER_DIR, for the test of the installed package (tests/install).
  set_property(GLOBAL APPEND PROPERTY LEASH_LIBRARIES "${name}=${CMAKE_CURRENT_SOURCE_DIR}/include")
endfunction()

# leash_add_link_deps(<name> TARGETS ...): an interface target leash_<name> (alias and export name
# leash::<name>) that links the imported shared-library targets TARGETS. In the build it links the
# targets themselves (with their usage requirements); the installed package links the library files
# they point to by absolute path, so that a consumer of leash need not run those packages' own config
# (PCL's finds VTK and Qt, seconds per configure) for libraries it only links. Only for shared
# libraries, whose files name their own dependencies.
function(leash_add_link_deps name)
  cmake_parse_arguments(ARG "" "" "TARGETS" ${ARGN})
  add_library(leash_${name} INTERFACE)
  add_library(leash::${name} ALIAS leash_${name})
  set_target_properties(leash_${name} PROPERTIES EXPORT_NAME ${name})
  foreach(t ${ARG_TARGETS})
    get_target_property(type ${t} TYPE)
    get_target_property(file ${t} IMPORTED_LOCATION_RELEASE)
    if(NOT file)
      get_target_property(file ${t} IMPORTED_LOCATION)
    endif()
    if(NOT type STREQUAL "SHARED_LIBRARY" OR NOT file)
      message(FATAL_ERROR "leash_add_link_deps(${name}): ${t} is not an imported shared library with a location")
    endif()
    target_link_libraries(leash_${name} INTERFACE $<BUILD_INTERFACE:${t}> $<INSTALL_INTERFACE:${file}>)
  endforeach()
  install(TARGETS leash_${name} EXPORT leashTargets)
endfunction()

# leash_add_test(<name> SOURCES ... DEPS ...): one gtest executable registered with CTest
# (tests are discovered per case so a failure names the case).
function(leash_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    LEASH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LEASH_BINARY_DIR="${PROJECT_BINARY_DIR}"
    LEASH_SHARED_DIR="${LEASH_SHARED_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  leash_target_properties(${name})
  # The test code itself at -O1 (after the build type's -O3; the sanitizer build is at -O1 already): the
  # code under test lives in the libraries, built at the full level, and the test files are mostly gtest
  # macros, whose optimisation took a large share of CI's build time (a test file compiles in about three
  # quarters of the time with GCC at -O1 than at -O3). Not -O0 under ASan: the map's and the planner's
  # inline code in the tests then runs tens of times slower.
  target_compile_options(${name} PRIVATE -O1)
  # gtest's header, parsed once for every test source (tests/CMakeLists.txt: leash_test_pch) where the
  # build is not a unity build (a unity build parses it once per batch already).
  if(TARGET leash_test_pch)
    target_precompile_headers(${name} REUSE_FROM leash_test_pch)
    target_compile_options(${name} PRIVATE -fPIC)
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()
