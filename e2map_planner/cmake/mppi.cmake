# (filled in by the mppi part)
add_library(e2map_mppi src/e2map_mppi_placeholder.cpp)
