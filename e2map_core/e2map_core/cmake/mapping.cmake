# The RGB-D map builder core (issue 8): back-projection, PCL filtering, OctoMap integration,
# 2-D projection with OpenCV morphology and per-cell feature means. Library e2map_mapping
# (ROS-free), its gtests, its benchmark and the pybind11 module e2map_mapping.

set(E2MAP_MAPPING_SOURCES
  src/mapping/map_builder_config.cpp
  src/mapping/depth_projection.cpp
  src/mapping/map_builder.cpp
  src/mapping/map_builder_features.cpp
  src/mapping/occupancy_projection.cpp
  src/mapping/octomap_insertion.cpp
)
set(E2MAP_MAPPING_HEADERS image_view.hpp map_builder_config.hpp depth_projection.hpp map_builder.hpp)

add_library(e2map_mapping ${E2MAP_MAPPING_SOURCES})
set(_mapping_guarded ${E2MAP_MAPPING_SOURCES} src/mapping/octomap_insertion.hpp)
foreach(_h ${E2MAP_MAPPING_HEADERS})
  list(APPEND _mapping_guarded include/e2map_core/mapping/${_h})
endforeach()
e2map_ros_free(e2map_mapping FILES ${_mapping_guarded})
target_include_directories(e2map_mapping PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(e2map_mapping SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_include_directories(e2map_mapping PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/mapping)
target_include_directories(e2map_mapping SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(e2map_mapping PUBLIC e2map_core ${PCL_COMMON_LIBRARIES} ${PCL_FILTERS_LIBRARIES}
  PRIVATE ${OCTOMAP_LIBRARIES} ${OpenCV_LIBS})
set_target_properties(e2map_mapping PROPERTIES POSITION_INDEPENDENT_CODE ON)

install(TARGETS e2map_mapping
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/e2map_core/mapping DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  e2map_add_gtests(test_mapping_ test/mapping
    NAMES map_builder map_builder_features map_builder_input
    ROS_FREE LIBRARIES e2map_mapping ${OCTOMAP_LIBRARIES}
    EXTRA_SOURCES test/mapping/gtest_main.cpp)
  target_include_directories(test_mapping_map_builder_input SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
endif()

# Python module e2map_mapping, into the devel space's python directory (import e2map_mapping
# after sourcing .devel/setup.bash).
if(DEFINED PYTHON_VERSION AND NOT DEFINED PYBIND11_PYTHON_VERSION)
  set(PYBIND11_PYTHON_VERSION ${PYTHON_VERSION})  # catkin's interpreter (PYTHON_EXECUTABLE)
endif()
find_package(pybind11 REQUIRED)
pybind11_add_module(e2map_mapping_py MODULE NO_EXTRAS python/e2map_mapping_py.cpp)
e2map_ros_free(e2map_mapping_py FILES python/e2map_mapping_py.cpp)
target_link_libraries(e2map_mapping_py PRIVATE e2map_mapping)
set_target_properties(e2map_mapping_py PROPERTIES OUTPUT_NAME e2map_mapping
  LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_PYTHON_DESTINATION})
install(TARGETS e2map_mapping_py LIBRARY DESTINATION ${CATKIN_GLOBAL_PYTHON_DESTINATION})

# Benchmark executable (not a test): run by bench/bench_mapping.sh.
add_executable(e2map_bench_mapping bench/bench_mapping.cpp)
target_link_libraries(e2map_bench_mapping e2map_mapping)
e2map_ros_free(e2map_bench_mapping FILES bench/bench_mapping.cpp test/mapping/synthetic_scene.hpp)
