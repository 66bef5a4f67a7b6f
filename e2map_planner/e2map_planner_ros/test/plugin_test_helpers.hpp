#pragma once
// Shared by the plugin-level rostests (test_planner_plugins, test_plugin_reconfigure): a pose
// helper and a fixture holding the navigation costmap of the sample room with the plugin loaders.

#include <memory>
#include <string>

#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <pluginlib/class_loader.hpp>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>

#include "e2map_planner_ros/global_planner.hpp"
#include "e2map_planner_ros/local_controller.hpp"
#include "e2map_planner_ros/navigation_costmap.hpp"

namespace e2map
{
namespace test
{
/// A pose at (x, y) [m] in `frame`, heading along +x.
inline geometry_msgs::PoseStamped pose(double x, double y, const std::string& frame = "map")
{
  geometry_msgs::PoseStamped p;
  p.header.frame_id = frame;
  p.pose.position.x = x;
  p.pose.position.y = y;
  p.pose.orientation.w = 1.0;
  return p;
}

/// The costmap of `~costmap` (the .test file's parameters), updated once with the robot at the
/// room's free start (1.0, 1.5), and the pluginlib loaders of planners and controllers.
class RoomCostmapTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    costmap_ = std::make_unique<NavigationCostmap>(ros::NodeHandle("~costmap"), tf_);
    std::string error;
    ASSERT_TRUE(costmap_->updateAt(1.0, 1.5, 0.0, nullptr, &error)) << error;
    ASSERT_TRUE(costmap_->snapshot());
  }

  /// A global planner plugin of `type`, initialised as `name` on the costmap.
  std::shared_ptr<GlobalPlanner> planner(const std::string& type, const std::string& name)
  {
    std::shared_ptr<GlobalPlanner> p = planners_.createUniqueInstance(type);
    p->initialize(name, costmap_.get());
    return p;
  }

  /// A local controller plugin of `type`, initialised as `name` on the costmap.
  std::shared_ptr<LocalController> controller(const std::string& type, const std::string& name)
  {
    std::shared_ptr<LocalController> c = controllers_.createUniqueInstance(type);
    c->initialize(name, costmap_.get());
    return c;
  }

  tf2_ros::Buffer tf_;
  std::unique_ptr<NavigationCostmap> costmap_;
  pluginlib::ClassLoader<GlobalPlanner> planners_{"e2map_planner_ros", "e2map::GlobalPlanner"};
  pluginlib::ClassLoader<LocalController> controllers_{"e2map_planner_ros", "e2map::LocalController"};
};

}  // namespace test
}  // namespace e2map
