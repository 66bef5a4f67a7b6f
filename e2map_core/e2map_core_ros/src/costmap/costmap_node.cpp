// e2map_costmap_node: the layered costmap on its own (like costmap_2d's costmap_2d_node), for
// looking at the layers in rviz or checking a configuration without the navigation node.
// Loads ~costmap (config/costmap.yaml), updates it at ~update_frequency at the robot pose from
// tf (or at the origin of the global frame when ~use_tf_pose is false) and publishes
// ~costmap/costmap when subscribed.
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
  tf2_ros::Buffer tf;
  tf2_ros::TransformListener listener(tf);
  e2map::costmap::LayeredCostmapROS costmap(ros::NodeHandle(pnh, "costmap"), &tf);
  for (const std::string& e : costmap.errors())
  {
    ROS_ERROR("e2map_costmap: %s", e.c_str());
  }
  ros::AsyncSpinner spinner(1);
  spinner.start();
  ros::Rate rate(frequency);
  while (ros::ok())
  {
    if (use_tf_pose)
    {
      e2map::costmap::UpdateReport report;
      std::string error;
      if (!costmap.updateMap(report, error))
      {
        ROS_WARN_THROTTLE(5.0, "e2map_costmap: %s", error.c_str());
      }
    }
    else
    {
      costmap.updateMap(0.0, 0.0, 0.0);
    }
    costmap.publish();
    rate.sleep();
  }
  return 0;
}
