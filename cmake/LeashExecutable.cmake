# leash_add_executable(<name> [SOURCES <file>...] [LIBRARIES <target>...])
#
# Builds a `leash` command line (every command and option of the shipped `leash`, the same main) with
# the caller's own components in it: an AoA estimator, leader tracker, follow set-point or local planner
# registered with leash::experiments::registry<I>().add<Params>(name, description, factory) from a
# namespace-scope initialiser (experiments/components.h) is then chosen by name in any spec.
#
# - SOURCES are compiled into the executable itself, so their registrations always run.
# - LIBRARIES are CMake targets of the caller's static or object libraries holding components. A static
#   library is linked whole ($<LINK_LIBRARY:WHOLE_ARCHIVE,...>): a registration is an initialiser that
#   nothing references, which the linker would otherwise drop with its object file. Shared libraries are
#   refused (their initialisers run only if the linker keeps the library; link their components into
#   a static or object library instead).
#
# Defined by the leash build (the shipped `leash` is leash_add_executable(leash)) and by the installed
# package's leashConfig.cmake (find_package(leash)); it links leash::main, the object library of main().
function(leash_add_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "leash_add_executable(${name}): unknown arguments ${ARG_UNPARSED_ARGUMENTS} "
                        "(expected SOURCES <file>... and LIBRARIES <target>...)")
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE leash::main)
  foreach(lib IN LISTS ARG_LIBRARIES)
    if(NOT TARGET ${lib})
      message(FATAL_ERROR "leash_add_executable(${name}): LIBRARIES ${lib} is not a target (define the library "
                          "with add_library before this call)")
    endif()
    get_target_property(type ${lib} TYPE)
    if(type STREQUAL "STATIC_LIBRARY")
      if(CMAKE_VERSION VERSION_LESS 3.24)
        message(FATAL_ERROR "leash_add_executable(${name}): linking the static library ${lib} whole needs CMake 3.24 "
                            "or newer ($<LINK_LIBRARY:WHOLE_ARCHIVE>); this is ${CMAKE_VERSION}")
      endif()
      target_link_libraries(${name} PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,${lib}>")
    elseif(type STREQUAL "OBJECT_LIBRARY")
      target_link_libraries(${name} PRIVATE ${lib})
    else()
      message(FATAL_ERROR "leash_add_executable(${name}): LIBRARIES ${lib} is a ${type}; expected a STATIC_LIBRARY or "
                          "OBJECT_LIBRARY, whose component registrations the executable keeps")
    endif()
  endforeach()
endfunction()
