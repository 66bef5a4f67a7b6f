cmake_minimum_required(VERSION 3.10)
project(e2map_tests)

find_package(catkin REQUIRED COMPONENTS roscpp rospy e2map_msgs geometry_msgs nav_msgs tf2_ros)
# e2map_sim (src/): the ROS-free MuJoCo simulator and world file reader
catkin_python_setup()
catkin_package()

# Integration suites, each part in its own file.
#   navigation.cmake - kinematic base test double and navigation rostests
file(GLOB E2MAP_TEST_PARTS ${CMAKE_CURRENT_SOURCE_DIR}/cmake/*.cmake)
foreach(part ${E2MAP_TEST_PARTS})
  include(${part})
endforeach()
