#pragma once
// Message <-> supervisor conversions of the e2map_navigation node (navigation.cpp and
// navigation_threads.cpp); ROS-side, tiny and inline.

#include <vector>

#include <geometry_msgs/PoseStamped.h>
#include <ros/time.h>
#include <tf2/utils.h>

#include "e2map_planner/navigation_supervisor.hpp"

namespace e2map
{

/// x, y and yaw of a pose message.
inline NavPose2D toNavPose(const geometry_msgs::PoseStamped& p)
{
  return NavPose2D{p.pose.position.x, p.pose.position.y, tf2::getYaw(p.pose.orientation)};
}

/// A path message as planar poses.
inline std::vector<NavPose2D> toNavPath(const std::vector<geometry_msgs::PoseStamped>& path)
{
  std::vector<NavPose2D> out;
  out.reserve(path.size());
  for (const auto& p : path)
  {
    out.push_back(toNavPose(p));
  }
  return out;
}

/// Time of the supervisor's clock (ROS time, simulated under use_sim_time), seconds.
inline double supervisorNow()
{
  return ros::Time::now().toSec();
}
}  // namespace e2map
