# The layered costmap (Lu et al. 2014 shape; the emotion layer of Kim et al. 2024) in three targets:
#   e2map_costmap_grid   - ROS-free core (grid, layer base, layered costmap, inflation, ray tracing),
#                          static + PIC, compiled into e2map_costmap
#   e2map_costmap        - the core + LayeredCostmapROS (pluginlib loading, tf, publishing);
#                          linked by the e2map_navigation node
#   e2map_costmap_layers - the layer plugins (layer_plugins.xml); loaded by pluginlib only, never
#                          linked directly (class_loader wants plugin libraries opened by itself).
#                          The static layer reads map files with the core library's map_server
#                          reader (e2map_core, map_io.hpp), images decoded by OpenCV.

# (the grid itself, Costmap2D, is part of the e2map_core library: the planners share it)
set(E2MAP_COSTMAP_GRID_SOURCES
  src/costmap/footprint.cpp
  src/costmap/layer.cpp
  src/costmap/layered_costmap.cpp
  src/costmap/grid_layer.cpp
  src/costmap/inflation.cpp
  src/costmap/cost_conversion.cpp
  src/costmap/raytrace.cpp
)
# Guard: the grid core and its headers must not include ROS headers (a configure-time scan;
# on Debian the ROS headers live in /usr/include, so include paths alone cannot keep them out).
set(E2MAP_COSTMAP_GRID_HEADERS cost_values.hpp costmap_2d.hpp footprint.hpp layer.hpp layered_costmap.hpp
  grid_layer.hpp inflation.hpp cost_conversion.hpp raytrace.hpp)
set(_costmap_scan ${E2MAP_COSTMAP_GRID_SOURCES})
foreach(_h ${E2MAP_COSTMAP_GRID_HEADERS})
  list(APPEND _costmap_scan include/e2map_core/costmap/${_h})
endforeach()
foreach(_f ${_costmap_scan})
  file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/${_f} _bad REGEX
    "#[ \t]*include[ \t]*[<\"](ros|roscpp|std_msgs|geometry_msgs|nav_msgs|map_msgs|sensor_msgs|tf2|tf2_ros|pluginlib|dynamic_reconfigure)/")
  if(_bad)
    message(FATAL_ERROR "the costmap grid core must stay ROS-free, but ${_f} has: ${_bad}")
  endif()
endforeach()

add_library(e2map_costmap_grid OBJECT ${E2MAP_COSTMAP_GRID_SOURCES})
set_target_properties(e2map_costmap_grid PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(DEFINED _e2map_poison_dir)
  # the same ros/*.h poison headers as the core library: the grid core must stay ROS-free
  target_include_directories(e2map_costmap_grid BEFORE PRIVATE ${_e2map_poison_dir})
endif()
target_include_directories(e2map_costmap_grid PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
# the same objects as a static library for the ROS-free gtests
add_library(e2map_costmap_grid_static STATIC $<TARGET_OBJECTS:e2map_costmap_grid>)
target_include_directories(e2map_costmap_grid_static PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(e2map_costmap_grid_static PUBLIC e2map_core)

add_library(e2map_costmap src/costmap/layered_costmap_ros.cpp $<TARGET_OBJECTS:e2map_costmap_grid>)
target_include_directories(e2map_costmap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(e2map_costmap SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(e2map_costmap PUBLIC e2map_core ${catkin_LIBRARIES})
add_dependencies(e2map_costmap ${catkin_EXPORTED_TARGETS})

set(E2MAP_COSTMAP_LAYER_SOURCES
  src/costmap/static_layer.cpp
  src/costmap/emotion_layer.cpp
  src/costmap/obstacle_layer.cpp
  src/costmap/inflation_layer.cpp
)
add_library(e2map_costmap_layers ${E2MAP_COSTMAP_LAYER_SOURCES})
target_include_directories(e2map_costmap_layers SYSTEM PRIVATE ${catkin_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(e2map_costmap_layers e2map_costmap e2map_core ${catkin_LIBRARIES} ${OpenCV_LIBS})
add_dependencies(e2map_costmap_layers ${PROJECT_NAME}_gencfg ${catkin_EXPORTED_TARGETS})

install(TARGETS e2map_costmap e2map_costmap_layers
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/e2map_core/costmap DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES layer_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# ---- tests ----
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # ROS-free gtests of the grid core (linked against the grid objects only)
  foreach(_t costmap_2d inflation layered_costmap cost_conversion raytrace)
    catkin_add_gtest(costmap_test_${_t} test/costmap/test_${_t}.cpp test/costmap/gtest_main.cpp)
    if(TARGET costmap_test_${_t})
      target_link_libraries(costmap_test_${_t} e2map_costmap_grid_static)
      target_compile_definitions(costmap_test_${_t} PRIVATE E2MAP_REPO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/..")
    endif()
  endforeach()
  # rostests: the layer plugins loaded by pluginlib from the parameter server
  add_rostest_gtest(rostest_layered_costmap test/costmap/layered_costmap.test test/costmap/rostest_layered_costmap.cpp)
  target_link_libraries(rostest_layered_costmap e2map_costmap ${GTEST_LIBRARIES})
  add_dependencies(rostest_layered_costmap e2map_costmap_layers)
  add_rostest_gtest(rostest_obstacle_layer test/costmap/obstacle_layer.test test/costmap/rostest_obstacle_layer.cpp)
  target_link_libraries(rostest_obstacle_layer e2map_costmap ${GTEST_LIBRARIES})
  add_dependencies(rostest_obstacle_layer e2map_costmap_layers)
endif()

# standalone node (costmap_2d_node's counterpart)
add_executable(e2map_costmap_node src/costmap/costmap_node.cpp)
target_link_libraries(e2map_costmap_node e2map_costmap ${catkin_LIBRARIES})
add_dependencies(e2map_costmap_node e2map_costmap_layers)
install(TARGETS e2map_costmap_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
