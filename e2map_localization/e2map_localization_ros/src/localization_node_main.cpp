// e2map_localization: Monte Carlo localization on the E2Map occupancy layer (package README).
#include <e2map_localization_ros/localization_node.hpp>

int main(int argc, char** argv)
{
  ros::init(argc, argv, "e2map_localization");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  e2map::LocalizationNode node(nh, pnh);
  if (!node.ok())
    return 1;
  ros::spin();
  return 0;
}
