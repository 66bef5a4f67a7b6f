<?xml version="1.0"?>
<package format="2">
  <name>e2map_msgs</name>
  <version>0.1.0</version>
  <description>Messages and services of the E2Map stack (Experience-and-Emotion Map, Kim et al. 2024). Every field documents its units and frame.</description>
  <maintainer email="maintainers@e2map-ros.org">E2Map ROS maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
