# navigation part: the kinematic base test double (test/nodes/kinematic_base.py) and the
# rostests of the e2map_navigation node against the real configuration (config/*.yaml).
catkin_install_python(PROGRAMS
  nodes/kinematic_base.py
  nodes/rostest_navigation.py
  nodes/rostest_navigation_emotion.py
  nodes/rostest_navigation_local_costmap.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(navigation.test)
  add_rostest(navigation_emotion.test)
  add_rostest(navigation_emotion_event.test)
  add_rostest(navigation_local_costmap.test)
endif()
