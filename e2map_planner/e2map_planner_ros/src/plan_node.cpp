// e2map_plan_node: one global planner plugin on the layered costmap, offered as a standalone
// ~make_plan service (nav_msgs/GetPlan), like global_planner's plan_node. No robot needed:
// the costmap is updated at the robot pose when tf has one, else at the map origin.
//
// Parameters (private): base_global_planner (default e2map_planner/DStarPlanner),
// costmap_update_frequency (Hz, default 5), costmap/... (config/costmap.yaml), and the
// planner's own parameters under ~<PluginName>/.
#include <cmath>
#include <exception>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

#include <nav_msgs/GetPlan.h>
#include <pluginlib/class_loader.hpp>
#include <ros/ros.h>
#include <tf2/utils.h>
#include <tf2_ros/transform_listener.h>

#include "e2map_planner_ros/global_planner.hpp"
#include "e2map_planner_ros/navigation_costmap.hpp"

namespace e2map
{

/// The plan node: a costmap, a planner plugin and the make_plan service.
class PlanNode
{
public:
  /// Builds everything from the private parameters; throws std::runtime_error on errors.
  PlanNode() : private_nh_("~"), tf_listener_(tf_), loader_("e2map_planner_ros", "e2map::GlobalPlanner")
  {
    std::string type = "e2map_planner/DStarPlanner";
    private_nh_.param("base_global_planner", type, type);
    double frequency = 5.0;
    private_nh_.param("costmap_update_frequency", frequency, frequency);
    if (!(frequency > 0.0) || !std::isfinite(frequency))
    {
      throw std::runtime_error(private_nh_.getNamespace() + "/costmap_update_frequency must be > 0 Hz");
    }
    costmap_ = std::make_unique<NavigationCostmap>(ros::NodeHandle(private_nh_, "costmap"), tf_);
    try
    {
      planner_ = loader_.createUniqueInstance(type);
    }
    catch (const pluginlib::PluginlibException& e)
    {
      throw std::runtime_error("cannot load the global planner '" + type + "': " + e.what());
    }
    const std::size_t slash = type.rfind('/');
    planner_->initialize(slash == std::string::npos ? type : type.substr(slash + 1), costmap_.get());
    service_ = private_nh_.advertiseService("make_plan", &PlanNode::makePlan, this);
    timer_ = private_nh_.createTimer(ros::Duration(1.0 / frequency), [this](const ros::TimerEvent&) { update(); });
    ROS_INFO("e2map_plan_node: %s on ~make_plan", type.c_str());
  }

private:
  void update()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string error;
    geometry_msgs::PoseStamped robot;
    bool ok = false;
    if (costmap_->getRobotPose(robot, nullptr))
    {
      ok = costmap_->updateAt(robot.pose.position.x, robot.pose.position.y, tf2::getYaw(robot.pose.orientation),
                              nullptr, &error);
    }
    else
    {
      ok = costmap_->updateAt(0.0, 0.0, 0.0, nullptr, &error);
    }
    if (!ok)
    {
      ROS_WARN_THROTTLE(5.0, "e2map_plan_node: costmap not updated: %s", error.c_str());
    }
  }

  bool makePlan(nav_msgs::GetPlan::Request& req, nav_msgs::GetPlan::Response& res)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    res.plan.header.frame_id = costmap_->globalFrame();
    res.plan.header.stamp = ros::Time::now();
    geometry_msgs::PoseStamped start;
    geometry_msgs::PoseStamped goal;
    std::string error;
    if (req.start.header.frame_id.empty() && !costmap_->getRobotPose(start, &error))
    {
      ROS_WARN("e2map_plan_node: make_plan: the start has no frame_id and %s", error.c_str());
      return true;
    }
    if (!req.start.header.frame_id.empty() && !costmap_->toGlobalFrame(req.start, start, &error))
    {
      ROS_WARN("e2map_plan_node: make_plan: %s", error.c_str());
      return true;
    }
    if (!costmap_->toGlobalFrame(req.goal, goal, &error))
    {
      ROS_WARN("e2map_plan_node: make_plan: %s", error.c_str());
      return true;
    }
    double cost = 0.0;
    const double tolerance = std::isfinite(req.tolerance) && req.tolerance > 0.0 ? req.tolerance : 0.0;
    Outcome code = Outcome::kPlanInternalError;
    try
    {
      code = planner_->makePlan(start, goal, tolerance, res.plan.poses, cost, error);
    }
    catch (const std::exception& e)
    {
      error = e.what();
    }
    if (code != Outcome::kOk)
    {
      res.plan.poses.clear();
      ROS_WARN("e2map_plan_node: make_plan: %s: %s", mbfName(code).c_str(), error.c_str());
    }
    else
    {
      ROS_INFO("e2map_plan_node: plan with %zu poses, cost %.3f", res.plan.poses.size(), cost);
    }
    return true;
  }

  ros::NodeHandle private_nh_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener tf_listener_;
  std::unique_ptr<NavigationCostmap> costmap_;
  pluginlib::ClassLoader<GlobalPlanner> loader_;
  std::shared_ptr<GlobalPlanner> planner_;
  std::mutex mutex_;
  ros::ServiceServer service_;
  ros::Timer timer_;
};

}  // namespace e2map

int main(int argc, char** argv)
{
  ros::init(argc, argv, "e2map_plan_node");
  try
  {
    e2map::PlanNode node;
    ros::spin();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("e2map_plan_node: %s", e.what());
    return 1;
  }
  return 0;
}
