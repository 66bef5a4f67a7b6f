<?xml version="1.0"?>
<package format="2">
  <name>e2map_planner_ros</name>
  <version>0.1.0</version>
  <description>ROS shells of the E2Map navigation cores: pluginlib global planners (D* Lite, A*, OMPL) and local controller (MPPI) with their interfaces, the MPPI critic plugins, the move_base-compatible e2map_navigation node and plan_node. The algorithms live in the ROS-free package e2map_planner.</description>
  <maintainer email="maintainers@e2map-ros.org">E2Map ROS maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>e2map_planner</depend>
  <depend>e2map_core</depend>
  <depend>e2map_core_ros</depend>
  <depend>roscpp</depend>
  <depend>e2map_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>move_base_msgs</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>pluginlib</depend>
  <depend>std_srvs</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>eigen</depend>
  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>rospy</test_depend>
  <export>
    <!-- planner and controller plugins (base classes defined here) -->
    <e2map_planner_ros plugin="${prefix}/planner_plugins.xml"/>
    <!-- MPPI critics (base class e2map::mppi::Critic, defined in e2map_planner) -->
    <e2map_planner plugin="${prefix}/mppi_critics.xml"/>
  </export>
</package>
