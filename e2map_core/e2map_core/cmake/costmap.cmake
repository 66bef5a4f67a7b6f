# The ROS-free costmap core (the shape of costmap_2d, Lu et al. 2014): layer base, layered
# costmap, inflation, ray tracing, footprint, cost conversion, on the core library's Costmap2D. Library
# e2map_costmap_grid, linked by e2map_core_ros's LayeredCostmapROS and layer plugins.

# (the grid itself, Costmap2D, is part of the e2map_core library: the planners share it)
set(E2MAP_COSTMAP_GRID_SOURCES
  src/costmap/footprint.cpp
  src/costmap/layer.cpp
  src/costmap/layered_costmap.cpp
  src/costmap/grid_layer.cpp
  src/costmap/inflation.cpp
  src/costmap/cost_conversion.cpp
  src/costmap/raytrace.cpp
  src/costmap/voxel_grid.cpp
)
set(E2MAP_COSTMAP_GRID_HEADERS cost_values.hpp costmap_2d.hpp footprint.hpp layer.hpp layered_costmap.hpp
  grid_layer.hpp inflation.hpp cost_conversion.hpp raytrace.hpp voxel_grid.hpp)

add_library(e2map_costmap_grid ${E2MAP_COSTMAP_GRID_SOURCES})
set(_costmap_guarded ${E2MAP_COSTMAP_GRID_SOURCES})
foreach(_h ${E2MAP_COSTMAP_GRID_HEADERS})
  list(APPEND _costmap_guarded include/e2map_core/costmap/${_h})
endforeach()
e2map_ros_free(e2map_costmap_grid FILES ${_costmap_guarded})
target_include_directories(e2map_costmap_grid PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(e2map_costmap_grid e2map_core)
set_target_properties(e2map_costmap_grid PROPERTIES POSITION_INDEPENDENT_CODE ON)

install(TARGETS e2map_costmap_grid
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/e2map_core/costmap DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  e2map_add_gtests(costmap_test_ test/costmap
    NAMES costmap_2d inflation layered_costmap cost_conversion raytrace footprint costmap_2d_compat
    ROS_FREE LIBRARIES e2map_costmap_grid
    EXTRA_SOURCES test/costmap/gtest_main.cpp
    DEFINITIONS E2MAP_REPO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")
endif()
