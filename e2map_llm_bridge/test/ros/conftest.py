# The rostest scripts in this folder (rostest_*.py) and the .test launch files need a
# ROS master and run only under rostest (catkin run_tests): pytest must not collect
# them. The test_*.py files here are unit tests of e2map_llm_bridge_ros (message classes, no master).
collect_ignore_glob = ["rostest_*", "*.test", "nodes/*"]
