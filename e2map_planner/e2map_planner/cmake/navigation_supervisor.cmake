# Navigation supervisor part: the ROS-free goal state machine, patience and abort policy, replan
# decision and goal-reached test that the e2map_navigation node (e2map_planner_ros) drives, and
# the outcome codes (mbf_msgs numbers) shared with the plugins. Library e2map_nav_supervisor.
set(E2MAP_NAV_SUPERVISOR_SOURCES src/navigation_supervisor.cpp src/outcome.cpp)
add_library(e2map_nav_supervisor ${E2MAP_NAV_SUPERVISOR_SOURCES})
e2map_ros_free(e2map_nav_supervisor FILES ${E2MAP_NAV_SUPERVISOR_SOURCES}
  include/e2map_planner/navigation_supervisor.hpp include/e2map_planner/outcome.hpp)
target_include_directories(e2map_nav_supervisor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(e2map_nav_supervisor SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(e2map_nav_supervisor PUBLIC ${catkin_LIBRARIES})  # e2map_core: GridGeometry
set_target_properties(e2map_nav_supervisor PROPERTIES POSITION_INDEPENDENT_CODE ON)

install(TARGETS e2map_nav_supervisor
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  e2map_add_gtests(test_ test NAMES navigation_supervisor ROS_FREE LIBRARIES e2map_nav_supervisor)
endif()
