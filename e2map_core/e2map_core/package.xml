<?xml version="1.0"?>
<package format="2">
  <name>e2map_core</name>
  <version>0.1.0</version>
  <description>E2Map core, ROS-free: grid, language features, emotion field and event update after Kim et al. 2024, cost mapping, map I/O, and the costmap grid core (layer base, layered costmap, inflation, ray tracing). No ROS dependency beyond catkin as the build tool; the ROS shells are in e2map_core_ros.</description>
  <maintainer email="maintainers@e2map-ros.org">E2Map ROS maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>libopencv-dev</depend>
  <depend>libpcl-all-dev</depend>
  <depend>octomap</depend>
  <build_depend>pybind11-dev</build_depend>
  <test_depend>gtest</test_depend>
</package>
