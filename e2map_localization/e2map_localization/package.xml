<?xml version="1.0"?>
<package format="2">
  <name>e2map_localization</name>
  <version>0.1.0</version>
  <description>E2Map Monte Carlo localization, ROS-free: MRPT 2.5's particle filter (fixed or KLD-adaptive sample count) with a likelihood field laser model on the E2Map occupancy layer, an odometry motion model, convergence and lost-robot detection with random-particle recovery. No ROS dependency beyond catkin as the build tool; the e2map_localization node is in e2map_localization_ros.</description>
  <maintainer email="maintainers@e2map-ros.org">E2Map ROS maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>e2map_core</depend>
  <depend>mrpt2</depend>
  <test_depend>gtest</test_depend>
</package>
