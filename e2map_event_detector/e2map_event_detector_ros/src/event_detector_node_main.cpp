// e2map_event_detector: events from laser, odometry, commands and contacts (package README).
#include <e2map_event_detector_ros/event_detector_node.hpp>

int main(int argc, char** argv)
{
  ros::init(argc, argv, "e2map_event_detector");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  e2map::EventDetectorNode node(nh, pnh);
  if (!node.ok())
    return 1;
  ros::spin();
  return 0;
}
