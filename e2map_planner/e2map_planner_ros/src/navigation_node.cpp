// e2map_navigation: the move_base-compatible navigation node of E2Map (see navigation.hpp).
#include <exception>

#include <ros/ros.h>

#include "e2map_planner_ros/navigation.hpp"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "e2map_navigation");
  try
  {
    e2map::Navigation navigation;
    ros::spin();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("e2map_navigation: %s", e.what());
    return 1;
  }
  return 0;
}
