<?xml version="1.0"?>
<package format="2">
  <name>e2map_core_ros</name>
  <version>0.1.0</version>
  <description>ROS shells of the E2Map core (Kim et al. 2024): the e2map_server node (owns the map, publishes cost and emotion grids, takes update/save/load service calls), the ROS message converters, and the layered costmap's ROS wrapper with its layer plugins (static, emotion, obstacle, inflation). The algorithms live in the ROS-free package e2map_core.</description>
  <maintainer email="maintainers@e2map-ros.org">E2Map ROS maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>e2map_core</depend>
  <depend>roscpp</depend>
  <depend>e2map_msgs</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>map_msgs</depend>
  <depend>std_srvs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>pluginlib</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>eigen</depend>
  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>rospy</test_depend>          <!-- e2map_server rostest nodes (test/*_check.py) -->
  <test_depend>python3-numpy</test_depend>
  <test_depend>python3-yaml</test_depend>
  <export>
    <!-- layer plugins of the base class e2map::costmap::Layer, defined in e2map_core -->
    <e2map_core plugin="${prefix}/layer_plugins.xml"/>
  </export>
</package>
