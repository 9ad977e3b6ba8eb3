# leash_recorded: recorded data formats. SigMF AoA recordings of the switched array (own reader and
# writer: no SigMF library is packaged in Debian; the data file is memory-mapped).
leash_add_library(recorded
  SOURCES
    src/sigmf_common.cc
    src/sigmf_reader.cc
    src/sigmf_writer.cc
  PUBLIC_DEPS leash::core
  PRIVATE_DEPS nlohmann_json::nlohmann_json)

# ETH/UCY pedestrian trajectories (own reader, no dependency).
target_sources(leash_recorded PRIVATE src/ethucy.cc)

# Recorded episodes (EPISODE_FORMAT.md): writer, replaying Source, ROS1 bag importer. LiDAR scans are
# PCD files through PCL, linked privately (no PCL type in the public headers; the installed package links
# the two shared libraries by path, leash::pcl_deps). The importer reads bags only through Ros1Bag, so with
# LEASH_ROS1=OFF it builds unchanged and throws Ros1Bag's InputError.
target_sources(leash_recorded PRIVATE
  src/episode_format.cc
  src/episode_writer.cc
  src/episode_reader.cc
  src/ros1_import.cc)
leash_add_link_deps(pcl_deps TARGETS pcl_io pcl_common)
target_link_libraries(leash_recorded PRIVATE leash::pcl_deps)

# ROS1 bags through Debian's rosbag_storage (packages in scripts/install_deps.sh); libbz2 and roslz4
# (rosbag's own decompressors) let the reader check compressed chunks before rosbag reads them. Debian builds it
# against ROS 2's pluginlib, whose headers sit one folder deeper, hence the extra include dirs. With
# LEASH_ROS1=ON (the default) a missing piece stops the configure instead of silently dropping the
# reader; -DLEASH_ROS1=OFF builds a stand-in whose Ros1Bag constructor throws InputError.
option(LEASH_ROS1 "Read ROS1 bags (Debian rosbag packages, see scripts/install_deps.sh)" ON)
if(LEASH_ROS1)
  set(_leash_ros1_missing "")
  set(_leash_ros1_includes "")
  foreach(spec "rosbag/bag.h;" "ros/time.h;" "sensor_msgs/LaserScan.h;" "sensor_msgs/PointCloud2.h;"
               "nav_msgs/Odometry.h;" "console_bridge/console.h;"
               "pluginlib/class_loader.hpp;pluginlib" "class_loader/class_loader.hpp;class_loader"
               "rcpputils/filesystem_helper.hpp;rcpputils" "rcutils/types.h;rcutils"
               "ament_index_cpp/get_package_prefix.hpp;ament_index_cpp" "bzlib.h;" "roslz4/lz4s.h;")
    list(GET spec 0 _hdr)
    list(LENGTH spec _n)
    set(_suffix "")
    if(_n GREATER 1)
      list(GET spec 1 _suffix)
    endif()
    string(MAKE_C_IDENTIFIER "LEASH_ROS1_INC_${_hdr}" _var)
    find_path(${_var} ${_hdr} PATH_SUFFIXES ${_suffix})
    if(${_var})
      list(APPEND _leash_ros1_includes ${${_var}})
    else()
      list(APPEND _leash_ros1_missing ${_hdr})
    endif()
  endforeach()
  set(_leash_ros1_libs "")
  foreach(lib rosbag_storage roscpp_serialization rostime cpp_common console_bridge class_loader
              rcpputils rcutils ament_index_cpp boost_system bz2 roslz4)
    find_library(LEASH_ROS1_LIB_${lib} ${lib})
    if(LEASH_ROS1_LIB_${lib})
      list(APPEND _leash_ros1_libs ${LEASH_ROS1_LIB_${lib}})
    else()
      list(APPEND _leash_ros1_missing lib${lib})
    endif()
  endforeach()
  if(_leash_ros1_missing)
    message(FATAL_ERROR "LEASH_ROS1 is ON but these ROS1 bag pieces were not found: ${_leash_ros1_missing}. "
                        "Run scripts/install_deps.sh, or configure with -DLEASH_ROS1=OFF to build without "
                        "the ROS1 bag reader.")
  endif()
  list(REMOVE_DUPLICATES _leash_ros1_includes)
  # The bag library as one interface target, also used by tests that write bags.
  add_library(leash_ros1_deps INTERFACE)
  add_library(leash::ros1_deps ALIAS leash_ros1_deps)
  target_include_directories(leash_ros1_deps SYSTEM INTERFACE ${_leash_ros1_includes})
  target_link_libraries(leash_ros1_deps INTERFACE ${_leash_ros1_libs})
  # Exported with leash_recorded, which links it privately (absolute paths: a static library's consumer links them).
  set_target_properties(leash_ros1_deps PROPERTIES EXPORT_NAME ros1_deps)
  install(TARGETS leash_ros1_deps EXPORT leashTargets)
  target_sources(leash_recorded PRIVATE src/ros1_bag.cc)
  target_link_libraries(leash_recorded PRIVATE leash::ros1_deps)
  message(STATUS "leash: ROS1 bag reader enabled")
else()
  target_sources(leash_recorded PRIVATE src/ros1_bag_unsupported.cc)
  message(STATUS "leash: ROS1 bag reader disabled (LEASH_ROS1=OFF)")
endif()
