# The layered costmap's ROS side (the grid core is e2map_core's e2map_costmap_grid):
#   e2map_costmap        - LayeredCostmapROS (pluginlib loading, tf, publishing); linked by the
#                          e2map_navigation node
#   e2map_costmap_layers - the layer plugins (layer_plugins.xml); loaded by pluginlib only, never
#                          linked directly (class_loader wants plugin libraries opened by itself).

add_library(e2map_costmap src/costmap/layered_costmap_ros.cpp src/costmap/layered_costmap_ros_services.cpp
  src/costmap/footprint_params.cpp)
target_include_directories(e2map_costmap PUBLIC include)
target_include_directories(e2map_costmap SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(e2map_costmap PUBLIC ${catkin_LIBRARIES})
add_dependencies(e2map_costmap ${catkin_EXPORTED_TARGETS})

set(E2MAP_COSTMAP_LAYER_SOURCES
  src/costmap/static_layer.cpp
  src/costmap/emotion_layer.cpp
  src/costmap/obstacle_layer.cpp
  src/costmap/voxel_layer.cpp
  src/costmap/inflation_layer.cpp
)
add_library(e2map_costmap_layers ${E2MAP_COSTMAP_LAYER_SOURCES})
target_include_directories(e2map_costmap_layers SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(e2map_costmap_layers e2map_costmap e2map_ros_conversions ${catkin_LIBRARIES})
add_dependencies(e2map_costmap_layers ${PROJECT_NAME}_gencfg ${catkin_EXPORTED_TARGETS})

install(TARGETS e2map_costmap e2map_costmap_layers
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(FILES layer_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # rostests: the layer plugins loaded by pluginlib from the parameter server
  foreach(_t layered_costmap obstacle_layer costmap_2d_style)
    add_rostest_gtest(rostest_${_t} test/costmap/${_t}.test test/costmap/rostest_${_t}.cpp)
    target_link_libraries(rostest_${_t} e2map_costmap ${GTEST_LIBRARIES})
    add_dependencies(rostest_${_t} e2map_costmap_layers)
  endforeach()
  # the costmap_2d compatibility suite: the layers made directly (no pluginlib in this binary)
  add_rostest_gtest(rostest_costmap_2d_compat test/costmap/costmap_2d_compat.test
    test/costmap/rostest_costmap_2d_compat.cpp test/costmap/rostest_costmap_2d_compat_footprint.cpp
    test/costmap/rostest_costmap_layers.cpp)
  target_link_libraries(rostest_costmap_2d_compat e2map_costmap_layers e2map_costmap ${GTEST_LIBRARIES})
endif()

# standalone node (costmap_2d_node's counterpart)
add_executable(e2map_costmap_node src/costmap/costmap_node.cpp)
target_link_libraries(e2map_costmap_node e2map_costmap ${catkin_LIBRARIES})
add_dependencies(e2map_costmap_node e2map_costmap_layers)
install(TARGETS e2map_costmap_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
