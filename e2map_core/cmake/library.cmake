# e2map_core: the ROS-free core library (Kim et al. 2024), its gtests and its benchmark.
# The library sees only its own include directory, Eigen and yaml-cpp: never
# ${catkin_INCLUDE_DIRS}. On Debian the ROS headers live in /usr/include, so include
# paths alone cannot keep them out; two guards do:
#   1. a configure-time scan that fails if a library source includes a ROS header;
#   2. poison headers for ros/*.h on the library's private include path (#error).

set(E2MAP_CORE_LIB_SOURCES
  src/grid_geometry.cpp
  src/emotion_field.cpp
  src/e2map.cpp
  src/event_update.cpp
  src/cost_mapping.cpp
  src/npy.cpp
  src/map_io.cpp
  src/costmap/costmap_2d.cpp  # the one cost grid (GridGeometry + uint8), shared with the planners
)
set(E2MAP_CORE_LIB_HEADERS
  grid_geometry.hpp emotion_field.hpp e2map.hpp event_update.hpp cost_mapping.hpp npy.hpp map_io.hpp
  result.hpp)

# Guard 1: scan the library's own files for ROS includes.
set(_e2map_ros_include_regex
  "#[ \t]*include[ \t]*[<\"](ros|roscpp|rosconsole|std_msgs|std_srvs|geometry_msgs|nav_msgs|map_msgs|sensor_msgs|visualization_msgs|tf|tf2|tf2_ros|tf2_geometry_msgs|pluginlib|dynamic_reconfigure|e2map_msgs|laser_geometry)/")
foreach(_f ${E2MAP_CORE_LIB_SOURCES})
  list(APPEND _e2map_core_scan ${CMAKE_CURRENT_SOURCE_DIR}/${_f})
endforeach()
foreach(_h ${E2MAP_CORE_LIB_HEADERS})
  list(APPEND _e2map_core_scan ${CMAKE_CURRENT_SOURCE_DIR}/include/e2map_core/${_h})
endforeach()
foreach(_f ${_e2map_core_scan})
  if(EXISTS ${_f})
    file(STRINGS ${_f} _bad REGEX "${_e2map_ros_include_regex}")
    if(_bad)
      message(FATAL_ERROR "e2map_core library must stay ROS-free, but ${_f} has: ${_bad}")
    endif()
  endif()
endforeach()

# Guard 2: poison headers shadowing ros/*.h for the library target only.
set(_e2map_poison_dir ${CMAKE_CURRENT_BINARY_DIR}/e2map_core_ros_poison)
foreach(_p ros/ros.h ros/console.h ros/node_handle.h ros/time.h ros/package.h ros/assert.h)
  file(WRITE ${_e2map_poison_dir}/${_p}
    "#error \"e2map_core (ROS-free library) must not include ROS headers (${_p})\"\n")
endforeach()

add_library(e2map_core ${E2MAP_CORE_LIB_SOURCES})
# Own include dirs only (PUBLIC for users of the library, poison first for the library itself).
target_include_directories(e2map_core BEFORE PRIVATE ${_e2map_poison_dir})
target_include_directories(e2map_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(e2map_core SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIR} ${EIGEN3_INCLUDE_DIRS})
target_link_libraries(e2map_core ${YAML_CPP_LIBRARIES})
set_target_properties(e2map_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

install(TARGETS e2map_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
foreach(_h ${E2MAP_CORE_LIB_HEADERS})
  install(FILES include/e2map_core/${_h} DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
endforeach()

# Benchmark executable (not a test): run by bench/bench_core.sh.
add_executable(e2map_bench_core bench/bench_core.cpp)
target_link_libraries(e2map_bench_core e2map_core)

# gtests: one file per core class.
if(CATKIN_ENABLE_TESTING)
  set(E2MAP_CORE_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/test/data)
  foreach(_t grid_geometry emotion_field e2map event_update cost_mapping npy map_io)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/test_${_t}.cpp)
      catkin_add_gtest(test_${_t} test/test_${_t}.cpp)
      if(TARGET test_${_t})
        target_link_libraries(test_${_t} e2map_core)
        target_compile_definitions(test_${_t} PRIVATE
          E2MAP_CORE_TEST_DATA="${E2MAP_CORE_TEST_DATA}"
          E2MAP_SOURCE_ROOT="${CMAKE_CURRENT_SOURCE_DIR}/..")
      endif()
    endif()
  endforeach()
endif()
