# dynamic_reconfigure parameters of the navigation plugins (included before catkin_package()):
# the grid planners' cost_weight and the MPPI controller's main parameters and critic weights.
# Targets that include the generated <e2map_planner/*Config.h> headers add a dependency on
# ${PROJECT_NAME}_gencfg (cmake/navigation.cmake).
generate_dynamic_reconfigure_options(
  cfg/GridPlanner.cfg
  cfg/MppiController.cfg
)

# The macro adds the devel include directory to every target of this directory; take it back
# so that the ROS-free cores (e2map_dstar, e2map_mppi, e2map_nav_supervisor) do not see the
# generated ROS headers. The plugin targets get it with ${catkin_INCLUDE_DIRS}.
get_directory_property(_e2map_planner_dir_includes INCLUDE_DIRECTORIES)
list(REMOVE_ITEM _e2map_planner_dir_includes ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
set_directory_properties(PROPERTIES INCLUDE_DIRECTORIES "${_e2map_planner_dir_includes}")
