<?xml version="1.0"?>
<package format="2">
  <name>e2map_planner</name>
  <version>0.1.0</version>
  <description>E2Map navigation: ROS-free D* Lite (Koenig and Likhachev 2002), A*, OMPL and MPPI (Williams et al. 2017) cores, their pluginlib wrappers, and the move_base-compatible e2map_navigation node.</description>
  <maintainer email="maintainers@e2map-ros.org">E2Map ROS maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>e2map_msgs</depend>
  <depend>e2map_core</depend>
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
  <depend>dynamic_reconfigure</depend>
  <depend>eigen</depend>
  <depend>ompl</depend>
  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
  <export>
    <e2map_planner plugin="${prefix}/planner_plugins.xml"/>
    <e2map_planner plugin="${prefix}/mppi_critics.xml"/>
  </export>
</package>
