// e2map_costmap_node: the layered costmap on its own (like costmap_2d's costmap_2d_node), for
// looking at the layers in rviz or checking a configuration without the navigation node.
// Loads ~costmap (config/costmap.yaml) and runs its map update thread (~costmap/update_frequency,
// ~costmap/publish_frequency, costmap_2d's names; ~update_frequency is still read when the
// costmap's is not set) at the robot pose from tf, or updates it at the origin of the global
// frame when ~use_tf_pose is false. Publishes ~costmap/costmap and ~costmap/costmap_updates.
#include <memory>
#include <string>

#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "e2map_core_ros/costmap/layered_costmap_ros.hpp"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "e2map_costmap");
  ros::NodeHandle pnh("~");
  double frequency = 5.0;
  bool use_tf_pose = true;
  pnh.param("update_frequency", frequency, 5.0);
  pnh.param("use_tf_pose", use_tf_pose, true);
  if (!(frequency > 0.0) || frequency > 1000.0)
  {
    ROS_ERROR("e2map_costmap: ~update_frequency must be in (0, 1000] Hz, got %f; using 5 Hz", frequency);
    frequency = 5.0;
  }
  if (!pnh.hasParam("costmap/update_frequency"))
  {
    pnh.setParam("costmap/update_frequency", frequency);
  }
  tf2_ros::Buffer tf;
  tf2_ros::TransformListener listener(tf);
  std::unique_ptr<e2map::costmap::LayeredCostmapROS> costmap;
  try
  {
    costmap = std::make_unique<e2map::costmap::LayeredCostmapROS>(ros::NodeHandle(pnh, "costmap"), &tf);
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("e2map_costmap: %s", e.what());
    return 1;
  }
  for (const std::string& e : costmap->errors())
  {
    ROS_ERROR("e2map_costmap: %s", e.c_str());
  }
  ros::AsyncSpinner spinner(1);
  spinner.start();
  if (use_tf_pose)
  {
    costmap->startUpdateThread();
    ros::waitForShutdown();
    costmap->stopUpdateThread();
    return 0;
  }
  ros::Rate rate(frequency);
  while (ros::ok())
  {
    costmap->updateMap(0.0, 0.0, 0.0);
    costmap->publish();
    rate.sleep();
  }
  return 0;
}
