<?xml version="1.0"?>
<package format="2">
  <name>e2map_planner</name>
  <version>0.1.0</version>
  <description>E2Map navigation cores, ROS-free: D* Lite (Koenig and Likhachev 2002), A* and OMPL grid planners with emotion as cost, and the MPPI controller (Williams et al. 2017) with its critics. No ROS dependency beyond catkin as the build tool; the plugins and the move_base-compatible e2map_navigation node are in e2map_planner_ros.</description>
  <maintainer email="maintainers@e2map-ros.org">E2Map ROS maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>e2map_core</depend>
  <depend>eigen</depend>
  <depend>ompl</depend>
  <test_depend>gtest</test_depend>
</package>
