# The `leash` command line: main.cc as the object library leash_main (leash::main, installed with the
# package), and the `leash` executable (<build>/bin/leash) made from it by leash_add_executable, the
# function a user's project calls to build a `leash` with its own components linked in
# (cmake/LeashExecutable.cmake, README "Extending leash from your own repository").
add_library(leash_main OBJECT main.cc)
add_library(leash::main ALIAS leash_main)
set_target_properties(leash_main PROPERTIES EXPORT_NAME main)
target_link_libraries(leash_main PUBLIC leash::experiments leash::baselines_aoa leash::metrics leash::recorded
                      PRIVATE $<BUILD_INTERFACE:CLI11::CLI11>)
target_compile_definitions(leash_main PRIVATE LEASH_VERSION="${PROJECT_VERSION}")
leash_target_properties(leash_main)
install(TARGETS leash_main EXPORT leashTargets OBJECTS DESTINATION ${CMAKE_INSTALL_LIBDIR}/leash)

leash_add_executable(leash)
leash_target_properties(leash)
install(TARGETS leash RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
