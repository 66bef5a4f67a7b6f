cmake_minimum_required(VERSION 3.10)
project(e2map_llm_bridge)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

# rospy nodes and their rostests
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/nodes.cmake)
