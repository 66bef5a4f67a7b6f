# navigation part: plugin interfaces and their pluginlib wrappers, the e2map_navigation node
# (move_base-compatible), the standalone plan node, and the plugin-level rostests.

# Costmap handle (NavigationCostmap) and the navigation node class. Kept out of the plugin
# library so that no executable links a library that pluginlib also opens.
add_library(e2map_planner_ros
  src/ros/navigation_costmap.cpp
  src/ros/navigation.cpp
)
target_include_directories(e2map_planner_ros PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(e2map_planner_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
target_link_libraries(e2map_planner_ros e2map_dstar ${catkin_LIBRARIES})
add_dependencies(e2map_planner_ros ${catkin_EXPORTED_TARGETS})

# Planner and controller plugins (planner_plugins.xml).
add_library(e2map_planner_plugins
  src/ros/grid_planner_plugin.cpp
  src/ros/mppi_controller_plugin.cpp
)
target_include_directories(e2map_planner_plugins PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(e2map_planner_plugins SYSTEM PUBLIC ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
target_link_libraries(e2map_planner_plugins e2map_planner_ros e2map_dstar e2map_mppi ${catkin_LIBRARIES})
add_dependencies(e2map_planner_plugins ${catkin_EXPORTED_TARGETS})

add_executable(e2map_navigation src/ros/navigation_node.cpp)
target_link_libraries(e2map_navigation e2map_planner_ros ${catkin_LIBRARIES})

add_executable(e2map_plan_node src/ros/plan_node.cpp)
target_link_libraries(e2map_plan_node e2map_planner_ros ${catkin_LIBRARIES})

install(TARGETS e2map_planner_ros e2map_planner_plugins e2map_navigation e2map_plan_node
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/e2map_planner/ros DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES planner_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # Plugin-level rostests: each .test under test/ros with its gtest node of the same name.
  file(GLOB _nav_plugin_tests ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/*.test)
  foreach(_test ${_nav_plugin_tests})
    get_filename_component(_name ${_test} NAME_WE)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/${_name}.cpp)
      add_rostest_gtest(${_name} test/ros/${_name}.test test/ros/${_name}.cpp)
      target_link_libraries(${_name} e2map_planner_ros ${catkin_LIBRARIES})
    else()
      add_rostest(test/ros/${_name}.test)
    endif()
  endforeach()
endif()
