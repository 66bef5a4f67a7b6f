# system part: the end-to-end self-reflection loop on the kinematic base (danger-sign
# scenario, Kim et al. 2024 Sec. IV): the event trigger and the stand-in camera nodes, and
# the system rostest through launch/demo.launch (test/system/, documented in test/README.md).
catkin_install_python(PROGRAMS
  nodes/event_trigger.py
  nodes/fake_camera.py
  system/rostest_reflection_loop.py
  system/rostest_eval_episode.py
  nodes/eval_runner.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(system/danger_sign_loop.test)
  # one short episode per scenario of the evaluation (launch/sim_demo.launch)
  foreach(scenario static danger_sign human_wall dynamic_door)
    add_rostest(system/eval_episode.test ARGS scenario:=${scenario})
  endforeach()
endif()
