# The install rules of the leash CMake package (`cmake --install BUILD --prefix P`):
#   P/include/leash/<area>/...            every library's public headers (leash_add_library)
#   P/lib/libleash_<name>.a               the static libraries, exported as leash::<name>
#   P/lib/leash/                          main()'s object file (leash::main)
#   P/lib/cmake/leash/                    leashConfig.cmake, leashConfigVersion.cmake, leashTargets.cmake,
#                                         LeashExecutable.cmake (leash_add_executable)
#   P/bin/leash                           the command line
# A project then calls find_package(leash 0.1 REQUIRED) with P in CMAKE_PREFIX_PATH. Versions 0.x are
# compatible within the same minor version only.
include(CMakePackageConfigHelpers)
set(LEASH_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/leash)
install(EXPORT leashTargets NAMESPACE leash:: DESTINATION ${LEASH_INSTALL_CMAKEDIR} FILE leashTargets.cmake)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/leashConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/leashConfig.cmake INSTALL_DESTINATION ${LEASH_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/leashConfigVersion.cmake VERSION ${PROJECT_VERSION}
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/leashConfig.cmake ${PROJECT_BINARY_DIR}/leashConfigVersion.cmake
              ${CMAKE_CURRENT_LIST_DIR}/LeashExecutable.cmake
        DESTINATION ${LEASH_INSTALL_CMAKEDIR})
