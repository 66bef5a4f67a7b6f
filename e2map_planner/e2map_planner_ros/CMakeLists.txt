cmake_minimum_required(VERSION 3.10)
project(e2map_planner_ros)
# ROS shells of the E2Map navigation cores (the ROS-free package e2map_planner): the plugin
# interfaces and their pluginlib wrappers (D* Lite / A* / OMPL global planners, MPPI local
# controller, MPPI critics), the move_base-compatible e2map_navigation node and plan_node.

set(E2MAP_PLANNER_ROS_COMPONENTS
  roscpp e2map_msgs e2map_core e2map_core_ros e2map_planner geometry_msgs nav_msgs visualization_msgs
  move_base_msgs actionlib actionlib_msgs tf2 tf2_ros tf2_geometry_msgs pluginlib dynamic_reconfigure std_srvs)
find_package(catkin REQUIRED COMPONENTS ${E2MAP_PLANNER_ROS_COMPONENTS})
e2map_cxx_defaults()  # C++17, Release by default, warnings (from e2map_core)
find_package(Eigen3 REQUIRED)

include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/dynamic_reconfigure.cmake)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES e2map_planner_ros
  CATKIN_DEPENDS ${E2MAP_PLANNER_ROS_COMPONENTS}
  DEPENDS EIGEN3
)

# navigation.cmake: plugin interfaces and wrappers, critic plugins, the nodes, their tests
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/navigation.cmake)
