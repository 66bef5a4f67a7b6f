# grid_planners part: ROS-free D* Lite, A* and OMPL planner cores (library e2map_dstar),
# their gtests and the benchmark executable. The library sees only its own headers, the
# ROS-free e2map_core library (Costmap2D, GridGeometry, cost values, Result), Eigen and OMPL
# (never ${catkin_INCLUDE_DIRS}), so a stray ROS include fails to compile.
add_library(e2map_dstar
  src/grid_planner.cpp
  src/indexed_heap.cpp
  src/astar.cpp
  src/dstar_lite.cpp
  src/dstar_lite_search.cpp
  src/ompl_planner.cpp
  src/ompl_grid.cpp
)
target_include_directories(e2map_dstar PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(e2map_dstar SYSTEM PUBLIC
  ${EIGEN3_INCLUDE_DIRS}
  ${OMPL_INCLUDE_DIRS})
target_link_libraries(e2map_dstar PUBLIC e2map_core ${OMPL_LIBRARIES})

# Benchmark (not a test): bench/bench_grid_planners.sh runs it.
add_executable(e2map_grid_planners_bench bench/bench_grid_planners.cpp)
target_link_libraries(e2map_grid_planners_bench e2map_dstar)

if(CATKIN_ENABLE_TESTING)
  foreach(_t indexed_heap astar dstar_lite ompl_planner)
    catkin_add_gtest(test_${_t} test/test_${_t}.cpp)
    if(TARGET test_${_t})
      target_link_libraries(test_${_t} e2map_dstar)
    endif()
  endforeach()
endif()
