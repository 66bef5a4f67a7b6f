<?xml version="1.0"?>
<package format="2">
  <name>e2map_llm_bridge</name>
  <version>0.1.0</version>
  <description>E2Map language-model bridge: a ROS-free Python library (model clients, prompts, answer parsing, goal APIs, grounding) and the rospy nodes goal_selector, reflection and instruction.</description>
  <maintainer email="maintainers@e2map-ros.org">E2Map ROS maintainers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>e2map_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>move_base_msgs</exec_depend>
  <exec_depend>cv_bridge</exec_depend>
  <exec_depend>actionlib_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>e2map_core_ros</test_depend>
  <test_depend>map_msgs</test_depend>
</package>
