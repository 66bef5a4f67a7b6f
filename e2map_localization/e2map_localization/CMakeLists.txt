cmake_minimum_required(VERSION 3.10)
project(e2map_localization)
# ROS-free Monte Carlo localization of E2Map on MRPT 2.5 (CMonteCarloLocalization2D with
# CParticleFilter, likelihood field laser model on the occupancy layer, Gaussian odometry
# model), with lost-robot recovery. Depends on catkin (the build tool), e2map_core (ROS-free)
# and MRPT only; guarded against ROS includes (e2map_ros_free from e2map_core). The
# e2map_localization node is the sibling package e2map_localization_ros.

find_package(catkin REQUIRED COMPONENTS e2map_core)
e2map_cxx_defaults()  # C++17, Release by default, warnings (from e2map_core)
find_package(mrpt-maps REQUIRED)
find_package(mrpt-slam REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES e2map_mcl
  CATKIN_DEPENDS e2map_core
)

set(E2MAP_MCL_SOURCES src/monte_carlo_localizer.cpp src/icp_refiner.cpp)
add_library(e2map_mcl ${E2MAP_MCL_SOURCES})
e2map_ros_free(e2map_mcl FILES ${E2MAP_MCL_SOURCES} include/e2map_localization/monte_carlo_localizer.hpp
  include/e2map_localization/icp_refiner.hpp)
target_include_directories(e2map_mcl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(e2map_mcl SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(e2map_mcl PUBLIC ${catkin_LIBRARIES} PRIVATE mrpt::slam mrpt::maps)
set_target_properties(e2map_mcl PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Benchmark (not a test): e2map_localization_ros/bench/bench_localization.sh runs it.
add_executable(e2map_localization_bench bench/bench_localization.cpp test/synthetic_scan.cpp)
target_link_libraries(e2map_localization_bench e2map_mcl)
e2map_ros_free(e2map_localization_bench FILES bench/bench_localization.cpp test/synthetic_scan.cpp)

install(TARGETS e2map_mcl e2map_localization_bench
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  e2map_add_gtests(test_ test NAMES monte_carlo_localizer icp_refiner ROS_FREE LIBRARIES e2map_mcl
    EXTRA_SOURCES test/synthetic_scan.cpp)
endif()
