#include "e2map_planner_ros/navigation_costmap.hpp"

#include <cmath>
#include <stdexcept>

#include <tf2/LinearMath/Quaternion.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

namespace e2map
{

NavigationCostmap::NavigationCostmap(const ros::NodeHandle& nh, tf2_ros::Buffer& tf) : tf_(tf)
{
  nh.param("transform_tolerance", transform_tolerance_, transform_tolerance_);
  if (!(transform_tolerance_ >= 0.0) || !std::isfinite(transform_tolerance_))
  {
    throw std::runtime_error(nh.getNamespace() + "/transform_tolerance must be a finite number >= 0 s");
  }
  layered_ = std::make_unique<costmap::LayeredCostmapROS>(nh, &tf_);
  if (!layered_->errors().empty())
  {
    std::string all;
    for (const auto& e : layered_->errors())
    {
      all += (all.empty() ? "" : "; ") + e;
    }
    throw std::runtime_error(nh.getNamespace() + ": " + all);
  }
  if (layered_->layeredCostmap().layers().empty())
  {
    throw std::runtime_error(nh.getNamespace() + "/plugins: no costmap layer configured");
  }
  global_frame_ = layered_->globalFrame();
  robot_base_frame_ = layered_->robotBaseFrame();
}

NavigationCostmap::~NavigationCostmap() = default;

bool NavigationCostmap::robotPose2D(double& x, double& y, double& yaw, std::string* error) const
{
  std::string message;
  if (!layered_->getRobotPose(x, y, yaw, message))
  {
    if (error)
    {
      *error = message;
    }
    return false;
  }
  return true;
}

bool NavigationCostmap::update(std::vector<int>* changed, std::string* error)
{
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  if (!robotPose2D(x, y, yaw, error))
  {
    return false;
  }
  return updateAt(x, y, yaw, changed, error);
}

bool NavigationCostmap::updateAt(double robot_x, double robot_y, double robot_yaw, std::vector<int>* changed,
                                 std::string* error)
{
  if (!std::isfinite(robot_x) || !std::isfinite(robot_y) || !std::isfinite(robot_yaw))
  {
    if (error)
    {
      *error = "robot pose is not finite";
    }
    return false;
  }
  std::lock_guard<std::recursive_mutex> costmap_lock(layered_->mutex());
  layered_->updateMap(robot_x, robot_y, robot_yaw);
  layered_->publish();
  bool resized = false;
  const std::vector<std::size_t> cells = layered_->takeChangedCells(&resized);
  const costmap::Costmap2D& master = layered_->costmap();
  if (master.sizeX() <= 0 || master.sizeY() <= 0)
  {
    if (error)
    {
      *error = "the costmap has no size yet (waiting for the map)";
    }
    return false;
  }
  bool first = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    first = !snapshot_;
  }
  if (!first && !resized && cells.empty())
  {
    return true;
  }
  auto grid = std::make_shared<const costmap::Costmap2D>(master);
  if (changed)
  {
    if (first || resized)
    {
      const int n = master.sizeX() * master.sizeY();
      changed->reserve(changed->size() + static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i)
      {
        changed->push_back(i);
      }
    }
    else
    {
      for (std::size_t c : cells)
      {
        changed->push_back(static_cast<int>(c));
      }
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  snapshot_ = std::move(grid);
  ++version_;
  return true;
}

bool NavigationCostmap::isCurrent() const
{
  std::lock_guard<std::recursive_mutex> costmap_lock(layered_->mutex());
  return layered_->isCurrent();
}

std::shared_ptr<const costmap::Costmap2D> NavigationCostmap::snapshot() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return snapshot_;
}

std::vector<costmap::FootprintPoint> NavigationCostmap::footprint() const
{
  std::lock_guard<std::recursive_mutex> costmap_lock(layered_->mutex());
  return layered_->footprint();
}

double NavigationCostmap::inscribedRadius() const
{
  std::lock_guard<std::recursive_mutex> costmap_lock(layered_->mutex());
  return layered_->inscribedRadius();
}

std::uint64_t NavigationCostmap::version() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return version_;
}

bool NavigationCostmap::getRobotPose(geometry_msgs::PoseStamped& pose, std::string* error) const
{
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  if (!robotPose2D(x, y, yaw, error))
  {
    return false;
  }
  pose.header.frame_id = global_frame_;
  pose.header.stamp = ros::Time::now();
  pose.pose.position.x = x;
  pose.pose.position.y = y;
  pose.pose.position.z = 0.0;
  tf2::Quaternion q;
  q.setRPY(0.0, 0.0, yaw);
  pose.pose.orientation = tf2::toMsg(q);
  return true;
}

bool NavigationCostmap::toGlobalFrame(const geometry_msgs::PoseStamped& in, geometry_msgs::PoseStamped& out,
                                      std::string* error) const
{
  if (in.header.frame_id.empty() || in.header.frame_id == global_frame_)
  {
    out = in;
    out.header.frame_id = global_frame_;
    return true;
  }
  try
  {
    geometry_msgs::PoseStamped latest = in;
    latest.header.stamp = ros::Time(0);  // newest transform: goals are static in their frame
    out = tf_.transform(latest, global_frame_, ros::Duration(transform_tolerance_));
    return true;
  }
  catch (const tf2::TransformException& e)
  {
    if (error)
    {
      *error = "cannot transform the pose from '" + in.header.frame_id + "' to '" + global_frame_ + "': " + e.what();
    }
    return false;
  }
}

}  // namespace e2map
