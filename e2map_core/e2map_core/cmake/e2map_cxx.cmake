# e2map_cxx_defaults(): the compiler settings every C++ package of the E2Map stack uses
# (exported to the other packages through catkin_package(CFG_EXTRAS)): C++17, which gcc 9 of
# ROS Noetic / Ubuntu 20.04 supports too, Release unless the caller chose a build type, and
# warnings on.
macro(e2map_cxx_defaults)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release)
  endif()
  add_compile_options(-Wall -Wextra)
endmacro()
