# (filled in by the navigation part)
add_library(e2map_planner_plugins src/e2map_planner_plugins_placeholder.cpp)
