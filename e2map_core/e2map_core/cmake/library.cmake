# e2map_core: the ROS-free core library (Kim et al. 2024), its gtests and its benchmark.
# The library sees only its own include directory, Eigen, yaml-cpp (and OpenCV where a source
# needs it): never ${catkin_INCLUDE_DIRS}; e2map_ros_free() guards it (cmake/e2map_ros_free.cmake).

set(E2MAP_CORE_LIB_SOURCES
  src/grid_geometry.cpp
  src/emotion_field.cpp
  src/e2map.cpp
  src/event_update.cpp
  src/cost_mapping.cpp
  src/npy.cpp
  src/map_io.cpp
)
set(E2MAP_CORE_LIB_HEADERS
  grid_geometry.hpp emotion_field.hpp e2map.hpp event_update.hpp cost_mapping.hpp npy.hpp map_io.hpp
  result.hpp)

add_library(e2map_core ${E2MAP_CORE_LIB_SOURCES})
set(_e2map_core_guarded ${E2MAP_CORE_LIB_SOURCES})
foreach(_h ${E2MAP_CORE_LIB_HEADERS})
  list(APPEND _e2map_core_guarded include/e2map_core/${_h})
endforeach()
e2map_ros_free(e2map_core FILES ${_e2map_core_guarded})
target_include_directories(e2map_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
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
e2map_ros_free(e2map_bench_core FILES bench/bench_core.cpp)

# gtests: one file per core class.
if(CATKIN_ENABLE_TESTING)
  e2map_add_gtests(test_ test
    NAMES grid_geometry emotion_field e2map event_update cost_mapping npy map_io
    LIBRARIES e2map_core
    DEFINITIONS E2MAP_CORE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
                E2MAP_SOURCE_ROOT="${CMAKE_CURRENT_SOURCE_DIR}/../..")
endif()
