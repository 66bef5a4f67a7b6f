# dynamic_reconfigure parameters of the navigation plugins (included before catkin_package()):
# the grid planners' cost_weight and the MPPI controller's main parameters and critic weights.
# Targets that include the generated <e2map_planner_ros/*Config.h> headers add a dependency on
# ${PROJECT_NAME}_gencfg (cmake/navigation.cmake).
generate_dynamic_reconfigure_options(
  cfg/GridPlanner.cfg
  cfg/MppiController.cfg
)

