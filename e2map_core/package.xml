<?xml version="1.0"?>
<package format="2">
  <name>e2map_core</name>
  <version>0.1.0</version>
  <description>E2Map core: a ROS-free C++ library (grid, language features, emotion field and event update after Kim et al. 2024, map I/O) and its thin ROS shells: the e2map_server node and the layered costmap with its layer plugins.</description>
  <maintainer email="maintainers@e2map-ros.org">E2Map ROS maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>e2map_msgs</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>map_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>pluginlib</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>laser_geometry</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>libopencv-dev</depend>
  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>rospy</test_depend>          <!-- e2map_server rostest nodes (test/ros/*_check.py) -->
  <test_depend>python3-numpy</test_depend>
  <test_depend>python3-yaml</test_depend>
  <export>
    <e2map_core plugin="${prefix}/layer_plugins.xml"/>
  </export>
</package>
