# (filled in by the grid_planners part)
add_library(e2map_dstar src/e2map_dstar_placeholder.cpp)
