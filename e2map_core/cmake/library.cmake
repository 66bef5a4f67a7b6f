# e2map_core: the ROS-free core library (Kim et al. 2024), its gtests and its benchmark.
# The library sees only its own include directory, Eigen and yaml-cpp: never
# ${catkin_INCLUDE_DIRS}. OpenCV is seen by one file only, src/io/image_io.cpp, built as the
# object target e2map_core_image_io and linked into the library privately. On Debian the ROS
# headers live in /usr/include, so include paths alone cannot keep them out; two guards do:
#   1. a configure-time scan that fails if a library source includes a ROS header;
#   2. poison headers for ros/*.h on the library's private include path (#error).

set(E2MAP_CORE_LIB_SOURCES
  src/grid_geometry.cpp
  src/emotion_field.cpp
  src/e2map.cpp
  src/event_update.cpp
  src/cost_mapping.cpp
  src/npy.cpp
  src/io/fs.cpp
  src/io/yaml_fields.cpp
  src/io/map_server_yaml.cpp
  src/io/e2map_directory.cpp
  src/io/e2map_directory_save.cpp
  src/io/object_labels.cpp
)
# Images through OpenCV (the only OpenCV user of the library).
set(E2MAP_CORE_IMAGE_SOURCES src/io/image_io.cpp)
set(E2MAP_CORE_LIB_HEADERS
  grid_geometry.hpp emotion_field.hpp e2map.hpp event_update.hpp cost_mapping.hpp npy.hpp map_io.hpp
  result.hpp io/image_io.hpp io/map_server_yaml.hpp io/e2map_directory.hpp)

# Guard 1: scan the library's own files for ROS includes.
set(_e2map_ros_include_regex
  "#[ \t]*include[ \t]*[<\"](ros|roscpp|rosconsole|std_msgs|std_srvs|geometry_msgs|nav_msgs|map_msgs|sensor_msgs|visualization_msgs|tf|tf2|tf2_ros|tf2_geometry_msgs|pluginlib|dynamic_reconfigure|e2map_msgs|laser_geometry)/")
foreach(_f ${E2MAP_CORE_LIB_SOURCES} ${E2MAP_CORE_IMAGE_SOURCES} src/io/fs.hpp src/io/yaml_fields.hpp)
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

add_library(e2map_core_image_io OBJECT ${E2MAP_CORE_IMAGE_SOURCES})
target_include_directories(e2map_core_image_io BEFORE PRIVATE ${_e2map_poison_dir})
target_include_directories(e2map_core_image_io PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(e2map_core_image_io SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
set_target_properties(e2map_core_image_io PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(e2map_core ${E2MAP_CORE_LIB_SOURCES} $<TARGET_OBJECTS:e2map_core_image_io>)
# Own include dirs only (PUBLIC for users of the library, poison first for the library itself;
# src/ for the private io/ helpers).
target_include_directories(e2map_core BEFORE PRIVATE ${_e2map_poison_dir})
target_include_directories(e2map_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(e2map_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(e2map_core SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIR} ${EIGEN3_INCLUDE_DIRS})
target_link_libraries(e2map_core PUBLIC ${YAML_CPP_LIBRARIES} PRIVATE ${OpenCV_LIBS})
set_target_properties(e2map_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

install(TARGETS e2map_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
foreach(_h ${E2MAP_CORE_LIB_HEADERS})
  get_filename_component(_sub ${_h} DIRECTORY)
  install(FILES include/e2map_core/${_h} DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}/${_sub})
endforeach()

# Benchmark executable (not a test): run by bench/bench_core.sh.
add_executable(e2map_bench_core bench/bench_core.cpp)
target_link_libraries(e2map_bench_core e2map_core)

# gtests: one file per core class.
if(CATKIN_ENABLE_TESTING)
  set(E2MAP_CORE_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/test/data)
  foreach(_t grid_geometry emotion_field e2map event_update cost_mapping npy image_io map_server_yaml
             e2map_directory)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/test_${_t}.cpp)
      catkin_add_gtest(test_${_t} test/test_${_t}.cpp)
      if(TARGET test_${_t})
        target_link_libraries(test_${_t} e2map_core)
        target_compile_definitions(test_${_t} PRIVATE
          E2MAP_CORE_TEST_DATA="${E2MAP_CORE_TEST_DATA}"
          E2MAP_SOURCE_ROOT="${CMAKE_CURRENT_SOURCE_DIR}/..")
      endif()
      if(TARGET test_${_t} AND _t STREQUAL "image_io")  # the test writes colour images itself
        target_include_directories(test_${_t} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
        target_link_libraries(test_${_t} ${OpenCV_LIBS})
      endif()
    endif()
  endforeach()
endif()
