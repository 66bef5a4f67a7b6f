# rospy nodes of the LLM bridge (owned by the nodes part) and their rostests.
# Doc: e2map_llm_bridge/README.md.
#   goal_selector  ~select_goals: instruction -> goal program -> grounded goal poses
#   reflection     event + camera frames -> description -> emotion -> e2map_server update
#   instruction    instruction -> goals -> move_base action, stop/resume/end on events
#   map_builder    RGB-D frames + tf -> E2Map (e2map_core's C++ map builder via e2map_mapping)
catkin_install_python(PROGRAMS
  nodes/goal_selector
  nodes/reflection
  nodes/instruction
  nodes/map_builder
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # One add_rostest line per .test file under test/ros (test nodes: test/ros/rostest_*.py;
  # the ROS-free test_*.py there run under pytest).
  add_rostest(test/ros/instruction_node.test)
  add_rostest(test/ros/goal_selector_node.test)
  add_rostest(test/ros/goal_selector_lm_nav.test)
  # These run the real e2map_server (package e2map_core_ros, a test_depend, so it is configured first).
  # llm_bridge_loop goes through launch/llm_bridge.launch: all three nodes, the event sequence.
  # goal_selector_follow_map: the goal selector takes up an object the server merged.
  foreach(_bridge_server_test reflection_node llm_bridge_loop model_faults goal_selector_follow_map)
    if(TARGET e2map_server)
      add_rostest(test/ros/${_bridge_server_test}.test DEPENDENCIES e2map_server)
    else()
      add_rostest(test/ros/${_bridge_server_test}.test)
    endif()
  endforeach()
endif()
