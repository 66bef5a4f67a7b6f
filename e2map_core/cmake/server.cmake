# The e2map_server node (thin ROS shell around the e2map_core library), its ROS message
# converters and their tests. Doc: e2map_core/README.md.

# ROS <-> E2Map converters (GridGeometry <-> MapMetaData, cost -> OccupancyGrid(Update),
# field <-> EmotionGrid). Other ROS parts of the package (costmap layers) may link it.
add_library(e2map_ros_conversions src/ros/conversions.cpp)
target_include_directories(e2map_ros_conversions PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(e2map_ros_conversions e2map_core ${catkin_LIBRARIES})
add_dependencies(e2map_ros_conversions ${catkin_EXPORTED_TARGETS})

add_executable(e2map_server src/ros/e2map_server.cpp src/ros/server_params.cpp src/ros/e2map_server_node.cpp)
target_include_directories(e2map_server PRIVATE include ${catkin_INCLUDE_DIRS})
target_link_libraries(e2map_server e2map_ros_conversions e2map_core ${catkin_LIBRARIES})
add_dependencies(e2map_server ${catkin_EXPORTED_TARGETS})

install(TARGETS e2map_ros_conversions e2map_server
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/e2map_core/ros DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  catkin_add_gtest(e2map_ros_conversions_test test/ros/conversions_test.cpp)
  if(TARGET e2map_ros_conversions_test)
    target_link_libraries(e2map_ros_conversions_test e2map_ros_conversions)
  endif()
  # Server rostests: test nodes are Python unittest scripts in test/ros/ (named *_check.py).
  # The e2map_server binary must exist before they run.
  foreach(server_test server_services server_bad_input server_autosave server_emotion_params)
    add_rostest(test/ros/${server_test}.test DEPENDENCIES e2map_server)
  endforeach()
endif()
