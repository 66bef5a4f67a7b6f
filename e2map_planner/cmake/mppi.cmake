# MPPI local controller part (Williams et al. 2017): ROS-free core library, critic plugins,
# gtests and the benchmark executable.

# ROS-free core: Eigen and the ROS-free e2map_core library (it reads the costmap snapshot,
# costmap::Costmap2D, directly), its own include directories (never catkin's), so that a stray
# ROS include fails to compile.
add_library(e2map_mppi
  src/mppi/types.cpp
  src/mppi/config.cpp
  src/mppi/noise.cpp
  src/mppi/motion_model.cpp
  src/mppi/critic.cpp
  src/mppi/critics.cpp
  src/mppi/critic_factory.cpp
  src/mppi/controller.cpp
)
target_include_directories(e2map_mppi PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${EIGEN3_INCLUDE_DIRS}
)
target_link_libraries(e2map_mppi PUBLIC e2map_core)
set_target_properties(e2map_mppi PROPERTIES POSITION_INDEPENDENT_CODE ON)

# pluginlib export of the critics (base class e2map::mppi::Critic, see mppi_critics.xml).
# Only this file sees pluginlib / class_loader.
add_library(e2map_mppi_critics src/mppi/critic_plugins.cpp)
target_include_directories(e2map_mppi_critics PRIVATE ${pluginlib_INCLUDE_DIRS})
find_library(E2MAP_MPPI_CLASS_LOADER_LIBRARY class_loader)
target_link_libraries(e2map_mppi_critics e2map_mppi ${pluginlib_LIBRARIES})
if(E2MAP_MPPI_CLASS_LOADER_LIBRARY)
  target_link_libraries(e2map_mppi_critics ${E2MAP_MPPI_CLASS_LOADER_LIBRARY})
endif()

# Benchmark (not a test): bench/bench_mppi.sh runs it and writes the JSON figures.
add_executable(e2map_mppi_bench bench/bench_mppi.cpp)
target_link_libraries(e2map_mppi_bench e2map_mppi)

install(TARGETS e2map_mppi e2map_mppi_critics e2map_mppi_bench
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/e2map_planner/mppi DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES mppi_critics.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  foreach(_mppi_test test_mppi_critics test_mppi_motion test_mppi_controller test_mppi_controller_limits)
    catkin_add_gtest(${_mppi_test} test/${_mppi_test}.cpp)
    target_link_libraries(${_mppi_test} e2map_mppi)
  endforeach()
  # ROS side: the critics through pluginlib (needs the devel space, as run_tests provides).
  catkin_add_gtest(test_mppi_plugins test/test_mppi_plugins.cpp)
  target_include_directories(test_mppi_plugins PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_mppi_plugins e2map_mppi ${catkin_LIBRARIES})
  add_dependencies(test_mppi_plugins e2map_mppi_critics)
endif()
