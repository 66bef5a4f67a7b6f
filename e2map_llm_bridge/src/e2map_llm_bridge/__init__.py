"""E2Map language-model bridge: ROS-free library (no rospy imports here)."""
