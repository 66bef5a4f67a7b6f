# MPPI local controller part (Williams et al. 2017): the controller core and its critics
# (library e2map_mppi), gtests and the benchmark executable. The pluginlib export of the critics
# is in e2map_planner_ros (critic_plugins.cpp, mppi_critics.xml).
set(E2MAP_MPPI_SOURCES
  src/mppi/types.cpp
  src/mppi/config.cpp
  src/mppi/noise.cpp
  src/mppi/motion_model.cpp
  src/mppi/critic.cpp
  src/mppi/critics.cpp
  src/mppi/critic_factory.cpp
  src/mppi/controller.cpp
)
add_library(e2map_mppi ${E2MAP_MPPI_SOURCES})
file(GLOB _e2map_mppi_headers RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} include/e2map_planner/mppi/*.hpp)
e2map_ros_free(e2map_mppi FILES ${E2MAP_MPPI_SOURCES} ${_e2map_mppi_headers})
target_include_directories(e2map_mppi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(e2map_mppi SYSTEM PUBLIC ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
target_link_libraries(e2map_mppi PUBLIC ${catkin_LIBRARIES})
set_target_properties(e2map_mppi PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Benchmark (not a test): bench/bench_mppi.sh runs it and writes the JSON figures.
add_executable(e2map_mppi_bench bench/bench_mppi.cpp)
target_link_libraries(e2map_mppi_bench e2map_mppi)
e2map_ros_free(e2map_mppi_bench FILES bench/bench_mppi.cpp)

install(TARGETS e2map_mppi e2map_mppi_bench
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  e2map_add_gtests(test_ test NAMES mppi_critics mppi_motion mppi_controller mppi_controller_limits
    ROS_FREE LIBRARIES e2map_mppi)
endif()
