// e2map_server: serves an E2Map (Kim et al. 2024) over ROS. See e2map_core/README.md.
//   rosrun e2map_core e2map_server _map:=<E2Map directory or map_server yaml>
#include <ros/ros.h>

#include "e2map_core_ros/e2map_server.hpp"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "e2map_server");
  ros::NodeHandle pnh("~");
  const e2map::ServerConfig config = e2map::readServerConfig(pnh);
  e2map::E2MapServer server(pnh, config);
  if (!server.ok())
  {
    ROS_FATAL("e2map_server: %s", server.startError().c_str());
    return 1;
  }
  ros::spin();
  return 0;
}
