cmake_minimum_required(VERSION 3.10)
project(e2map_core)
# The ROS-free core of E2Map (Kim et al. 2024): grid, language features, emotion field and event
# update, cost mapping, map I/O, and the ROS-free costmap grid (layer base, layered costmap,
# inflation, ray tracing), and the RGB-D map builder. Depends on catkin (the build tool), Eigen,
# yaml-cpp, OpenCV, PCL, OctoMap and pybind11 only;
# every target is guarded against ROS includes (cmake/e2map_ros_free.cmake). The ROS shells
# (e2map_server, layer plugins) are the sibling package e2map_core_ros.


find_package(catkin REQUIRED)
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(yaml-cpp REQUIRED)
find_package(PCL REQUIRED COMPONENTS common filters)
find_package(octomap REQUIRED)

include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/e2map_cxx.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/e2map_ros_free.cmake)
e2map_cxx_defaults()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES e2map_core e2map_costmap_grid e2map_mapping
  DEPENDS EIGEN3 OpenCV PCL
  CFG_EXTRAS e2map_cxx.cmake e2map_ros_free.cmake
)

# Parts, each in its own file:
#   library.cmake - the core library, its gtests and benchmark
#   costmap.cmake - the ROS-free costmap grid core and its gtests
#   mapping.cmake - the RGB-D map builder (PCL, OctoMap), its gtests, bench and Python module
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/library.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/costmap.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/mapping.cmake)
