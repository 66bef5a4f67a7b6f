cmake_minimum_required(VERSION 3.10)
project(e2map_planner)
# ROS-free navigation cores of E2Map: the grid planners D* Lite (Koenig and Likhachev 2002), A*
# and OMPL, the MPPI controller (Williams et al. 2017) with its critics, and the navigation
# supervisor. Depends on catkin
# (the build tool), e2map_core (ROS-free), Eigen and OMPL only; every target is guarded against
# ROS includes (e2map_ros_free from e2map_core). The plugins and the e2map_navigation node are
# the sibling package e2map_planner_ros.

find_package(catkin REQUIRED COMPONENTS e2map_core)
e2map_cxx_defaults()  # C++17, Release by default, warnings (from e2map_core)
find_package(Eigen3 REQUIRED)
find_package(ompl REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES e2map_dstar e2map_mppi e2map_nav_supervisor
  CATKIN_DEPENDS e2map_core
  DEPENDS EIGEN3
)

# Parts, each in its own file:
#   grid_planners.cmake - D* Lite, A*, OMPL planner cores, gtests, benchmark
#   mppi.cmake          - MPPI controller core and critics, gtests, benchmark
#   navigation_supervisor.cmake - goal state machine, patience, replanning; outcome codes
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/grid_planners.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/mppi.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/navigation_supervisor.cmake)
