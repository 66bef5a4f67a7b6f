# e2map_ros_free(<target> FILES <source or header> ...)
#
# Guards a ROS-free target of the E2Map stack (exported to other packages through
# catkin_package(CFG_EXTRAS), so e2map_planner uses the same guard). On Debian the ROS headers
# live in /usr/include, so include paths alone cannot keep them out; two guards do:
#   1. a configure-time scan of the target's own files that fails on any ROS include;
#   2. poison headers shadowing ros/*.h on the target's private include path (#error), which
#      also catch a ROS header pulled in indirectly.
set(E2MAP_ROS_INCLUDE_REGEX
  "#[ \t]*include[ \t]*[<\"](ros|roscpp|rosconsole|rosbag|std_msgs|std_srvs|geometry_msgs|nav_msgs|map_msgs|sensor_msgs|visualization_msgs|move_base_msgs|actionlib|actionlib_msgs|tf|tf2|tf2_ros|tf2_geometry_msgs|pluginlib|class_loader|dynamic_reconfigure|e2map_msgs|laser_geometry|cv_bridge|e2map_core_ros|e2map_planner_ros)/")

function(e2map_ros_free target)
  cmake_parse_arguments(ARG "" "" "FILES" ${ARGN})
  foreach(_f ${ARG_FILES})
    if(NOT IS_ABSOLUTE ${_f})
      set(_f ${CMAKE_CURRENT_SOURCE_DIR}/${_f})
    endif()
    if(NOT EXISTS ${_f})
      message(FATAL_ERROR "e2map_ros_free(${target}): listed file ${_f} does not exist")
    endif()
    file(STRINGS ${_f} _bad REGEX "${E2MAP_ROS_INCLUDE_REGEX}")
    if(_bad)
      message(FATAL_ERROR "${target} must stay ROS-free, but ${_f} has: ${_bad}")
    endif()
  endforeach()
  set(_poison ${CMAKE_CURRENT_BINARY_DIR}/e2map_ros_poison)
  foreach(_p ros/ros.h ros/console.h ros/node_handle.h ros/time.h ros/package.h ros/assert.h
             pluginlib/class_loader.hpp tf2_ros/buffer.h)
    if(NOT EXISTS ${_poison}/${_p})
      file(WRITE ${_poison}/${_p}
        "#error \"a ROS-free target of the E2Map stack must not include ROS headers (${_p})\"\n")
    endif()
  endforeach()
  target_include_directories(${target} BEFORE PRIVATE ${_poison})
endfunction()

# e2map_add_gtests(<prefix> <dir> NAMES <n> ... LIBRARIES <lib> ... [DEFINITIONS <d> ...]
#                  [EXTRA_SOURCES <file> ...] [ROS_FREE])
# Registers one gtest per name from <dir>/test_<n>.cpp. A listed test whose source is missing
# fails the configure step (a test must never vanish silently). ROS_FREE puts each test under
# the e2map_ros_free guard too (the tests of a ROS-free package need no ROS either).
function(e2map_add_gtests prefix dir)
  cmake_parse_arguments(ARG "ROS_FREE" "" "NAMES;LIBRARIES;DEFINITIONS;EXTRA_SOURCES" ${ARGN})
  foreach(_t ${ARG_NAMES})
    set(_src ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/test_${_t}.cpp)
    if(NOT EXISTS ${_src})
      message(FATAL_ERROR "gtest source ${_src} is listed but missing")
    endif()
    catkin_add_gtest(${prefix}${_t} ${dir}/test_${_t}.cpp ${ARG_EXTRA_SOURCES})
    if(NOT TARGET ${prefix}${_t})
      message(FATAL_ERROR "gtest ${prefix}${_t} could not be created (is gtest installed?)")
    endif()
    target_link_libraries(${prefix}${_t} ${ARG_LIBRARIES})
    if(ARG_ROS_FREE)
      e2map_ros_free(${prefix}${_t} FILES ${dir}/test_${_t}.cpp ${ARG_EXTRA_SOURCES})
    endif()
    if(ARG_DEFINITIONS)
      target_compile_definitions(${prefix}${_t} PRIVATE ${ARG_DEFINITIONS})
    endif()
  endforeach()
endfunction()
