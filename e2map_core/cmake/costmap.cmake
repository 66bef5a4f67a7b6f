# (filled in by the costmap part)
add_library(e2map_costmap src/e2map_costmap_placeholder.cpp)
