# grid_planners part: ROS-free D* Lite, A* and OMPL planner cores (library e2map_dstar),
# their gtests and the benchmark executable. The library sees only its own headers, Eigen and
# OMPL (never ${catkin_INCLUDE_DIRS}), so a stray ROS include fails to compile.
add_library(e2map_dstar
  src/grid_planner.cpp
  src/indexed_heap.cpp
  src/astar.cpp
  src/dstar_lite.cpp
  src/ompl_planner.cpp
)
target_include_directories(e2map_dstar PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(e2map_dstar SYSTEM PUBLIC
  ${EIGEN3_INCLUDE_DIRS}
  ${OMPL_INCLUDE_DIRS})
target_link_libraries(e2map_dstar PUBLIC ${OMPL_LIBRARIES})

# Benchmark (not a test): bench/bench_grid_planners.sh runs it.
add_executable(e2map_grid_planners_bench bench/bench_grid_planners.cpp)
target_link_libraries(e2map_grid_planners_bench e2map_dstar)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_indexed_heap test/test_indexed_heap.cpp)
  if(TARGET test_indexed_heap)
    target_link_libraries(test_indexed_heap e2map_dstar)
  endif()
  catkin_add_gtest(test_astar test/test_astar.cpp)
  if(TARGET test_astar)
    target_link_libraries(test_astar e2map_dstar)
  endif()
  catkin_add_gtest(test_dstar_lite test/test_dstar_lite.cpp)
  if(TARGET test_dstar_lite)
    target_link_libraries(test_dstar_lite e2map_dstar)
  endif()
  catkin_add_gtest(test_ompl_planner test/test_ompl_planner.cpp)
  if(TARGET test_ompl_planner)
    target_link_libraries(test_ompl_planner e2map_dstar)
  endif()
endif()
