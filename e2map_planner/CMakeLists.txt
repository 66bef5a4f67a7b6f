cmake_minimum_required(VERSION 3.10)
project(e2map_planner)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)

set(E2MAP_PLANNER_ROS_COMPONENTS
  roscpp e2map_msgs e2map_core geometry_msgs nav_msgs visualization_msgs move_base_msgs
  actionlib actionlib_msgs tf2 tf2_ros tf2_geometry_msgs pluginlib dynamic_reconfigure)
find_package(catkin REQUIRED COMPONENTS ${E2MAP_PLANNER_ROS_COMPONENTS})
find_package(Eigen3 REQUIRED)
find_package(ompl REQUIRED)

include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/dynamic_reconfigure.cmake)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES e2map_dstar e2map_mppi e2map_nav_supervisor e2map_planner_ros
  CATKIN_DEPENDS ${E2MAP_PLANNER_ROS_COMPONENTS}
  DEPENDS EIGEN3
)

# Parts, each in its own file:
#   grid_planners.cmake - ROS-free D* Lite, A*, OMPL planner cores, gtests, benchmark
#   mppi.cmake          - ROS-free MPPI controller core and critics, gtests, benchmark
#   navigation.cmake    - plugin interfaces and wrappers, e2map_navigation node, rostests
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/grid_planners.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/mppi.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/navigation.cmake)
