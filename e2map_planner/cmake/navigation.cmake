# navigation part: plugin interfaces and their pluginlib wrappers, the e2map_navigation node
# (move_base-compatible), the standalone plan node, and the plugin-level rostests.

# ROS-free navigation supervisor (goal state machine, patience, replan decision) and the
# outcome codes: own include dir plus e2map_core's header-only result.hpp, never
# ${catkin_INCLUDE_DIRS}; a source scan and poison ros/ headers keep ROS out.
set(_e2map_nav_core_sources src/navigation_supervisor.cpp src/outcome.cpp)
foreach(_f ${_e2map_nav_core_sources} include/e2map_planner/navigation_supervisor.hpp
        include/e2map_planner/ros/outcome.hpp)
  file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/${_f} _bad
    REGEX "#[ \t]*include[ \t]*[<\"](ros|tf2|tf2_ros|geometry_msgs|nav_msgs|actionlib|pluginlib)/")
  if(_bad)
    message(FATAL_ERROR "the navigation supervisor must stay ROS-free, but ${_f} has: ${_bad}")
  endif()
endforeach()
set(_e2map_nav_poison_dir ${CMAKE_CURRENT_BINARY_DIR}/e2map_nav_supervisor_ros_poison)
foreach(_p ros/ros.h ros/time.h ros/console.h)
  file(WRITE ${_e2map_nav_poison_dir}/${_p} "#error \"the navigation supervisor must not include ${_p}\"\n")
endforeach()
find_path(E2MAP_PLANNER_RESULT_INCLUDE_DIR e2map_core/result.hpp
  PATHS ${e2map_core_INCLUDE_DIRS} ${CMAKE_CURRENT_SOURCE_DIR}/../e2map_core/include NO_DEFAULT_PATH)
add_library(e2map_nav_supervisor ${_e2map_nav_core_sources})
target_include_directories(e2map_nav_supervisor BEFORE PRIVATE ${_e2map_nav_poison_dir})
target_include_directories(e2map_nav_supervisor PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${E2MAP_PLANNER_RESULT_INCLUDE_DIR})
set_target_properties(e2map_nav_supervisor PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Costmap handle (NavigationCostmap) and the navigation node class. Kept out of the plugin
# library so that no executable links a library that pluginlib also opens.
add_library(e2map_planner_ros
  src/ros/navigation_costmap.cpp
  src/ros/navigation.cpp
  src/ros/navigation_threads.cpp
)
target_include_directories(e2map_planner_ros PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(e2map_planner_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
target_link_libraries(e2map_planner_ros e2map_nav_supervisor e2map_dstar ${catkin_LIBRARIES})
add_dependencies(e2map_planner_ros ${catkin_EXPORTED_TARGETS})

# Planner and controller plugins (planner_plugins.xml).
add_library(e2map_planner_plugins
  src/ros/grid_planner_plugin.cpp
  src/ros/mppi_controller_plugin.cpp
  src/ros/mppi_controller_reconfigure.cpp
)
target_include_directories(e2map_planner_plugins PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(e2map_planner_plugins SYSTEM PUBLIC ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
target_link_libraries(e2map_planner_plugins e2map_planner_ros e2map_dstar e2map_mppi ${catkin_LIBRARIES})
add_dependencies(e2map_planner_plugins ${catkin_EXPORTED_TARGETS} ${PROJECT_NAME}_gencfg)

add_executable(e2map_navigation src/ros/navigation_node.cpp)
target_link_libraries(e2map_navigation e2map_planner_ros ${catkin_LIBRARIES})

add_executable(e2map_plan_node src/ros/plan_node.cpp)
target_link_libraries(e2map_plan_node e2map_planner_ros ${catkin_LIBRARIES})

install(TARGETS e2map_nav_supervisor e2map_planner_ros e2map_planner_plugins e2map_navigation e2map_plan_node
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/e2map_planner/ros DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES include/e2map_planner/navigation_supervisor.hpp DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES planner_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_navigation_supervisor test/test_navigation_supervisor.cpp)
  if(TARGET test_navigation_supervisor)
    target_link_libraries(test_navigation_supervisor e2map_nav_supervisor)
  endif()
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
