# mapping part: the simulator's mapping bag played into the live map builder node
# (test/mapping/mapping_bag.test, test/README.md "Mapping").
catkin_install_python(PROGRAMS
  nodes/rostest_mapping_bag.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(mapping/mapping_bag.test)
endif()
