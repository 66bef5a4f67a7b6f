<?xml version="1.0"?>
<package format="2">
  <name>e2map_tests</name>
  <version>0.1.0</version>
  <description>E2Map integration suites: rostest launch files against the real configuration, bags, test doubles (kinematic base), the MuJoCo simulator (ROS-free Python package e2map_sim and its rospy node) and scenarios.</description>
  <maintainer email="maintainers@e2map-ros.org">E2Map ROS maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>rospy</depend>
  <depend>e2map_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>tf2_ros</depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- e2map_sim also needs the PyPI package mujoco (no rosdep key; tools/requirements.txt) -->
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>actionlib</test_depend>
  <test_depend>actionlib_msgs</test_depend>
  <test_depend>move_base_msgs</test_depend>
  <test_depend>e2map_core_ros</test_depend>
  <test_depend>e2map_planner_ros</test_depend>
  <test_depend>e2map_llm_bridge</test_depend>
  <test_depend>python3-pytest</test_depend>
</package>
