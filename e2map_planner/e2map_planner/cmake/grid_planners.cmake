# grid_planners part: D* Lite, A* and OMPL planner cores (library e2map_dstar), their gtests and
# the benchmark executable. The library sees its own headers, e2map_core, Eigen and OMPL, never a
# ROS header (e2map_ros_free).
set(E2MAP_DSTAR_SOURCES
  src/grid_planner.cpp
  src/indexed_heap.cpp
  src/astar.cpp
  src/dstar_lite.cpp
  src/dstar_lite_search.cpp
  src/ompl_planner.cpp
  src/ompl_grid.cpp
)
add_library(e2map_dstar ${E2MAP_DSTAR_SOURCES})
file(GLOB _e2map_dstar_headers RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} include/e2map_planner/*.hpp)
e2map_ros_free(e2map_dstar FILES ${E2MAP_DSTAR_SOURCES} ${_e2map_dstar_headers} src/ompl_grid.hpp)
target_include_directories(e2map_dstar PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(e2map_dstar SYSTEM PUBLIC ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS} ${OMPL_INCLUDE_DIRS})
target_link_libraries(e2map_dstar PUBLIC ${catkin_LIBRARIES} ${OMPL_LIBRARIES})
set_target_properties(e2map_dstar PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Benchmark (not a test): bench/bench_grid_planners.sh runs it.
add_executable(e2map_grid_planners_bench bench/bench_grid_planners.cpp)
target_link_libraries(e2map_grid_planners_bench e2map_dstar)
e2map_ros_free(e2map_grid_planners_bench FILES bench/bench_grid_planners.cpp)

install(TARGETS e2map_dstar e2map_grid_planners_bench
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/e2map_planner DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  e2map_add_gtests(test_ test NAMES indexed_heap astar dstar_lite ompl_planner ROS_FREE LIBRARIES e2map_dstar)
endif()
