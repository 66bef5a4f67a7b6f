# grid_planners part: ROS-free D* Lite, A* and OMPL planner cores (library e2map_dstar),
# their gtests and the benchmark executable. The library sees only its own headers, Eigen and
# OMPL (never ${catkin_INCLUDE_DIRS}), so a stray ROS include fails to compile.
add_library(e2map_dstar
  src/grid_planner.cpp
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

