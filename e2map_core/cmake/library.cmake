# (filled in by the library part)
add_library(e2map_core src/e2map_core_placeholder.cpp)
