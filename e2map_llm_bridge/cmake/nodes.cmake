# rospy nodes of the LLM bridge (owned by the nodes part) and their rostests.
#   goal_selector  ~select_goals: instruction -> goal program -> grounded goal poses
#   reflection     event + camera frames -> description -> emotion -> e2map_server update
#   instruction    instruction -> goals -> move_base action, stop/resume on events
catkin_install_python(PROGRAMS
  nodes/instruction
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # One add_rostest line per .test file under test/ros.
  add_rostest(test/ros/instruction_node.test)
endif()
