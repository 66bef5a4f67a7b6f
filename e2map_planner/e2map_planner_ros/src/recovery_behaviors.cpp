// The recovery plugins of e2map_navigation (recovery_behavior.hpp): clear costmap layers,
// rotate in place, back up. Exported in planner_plugins.xml.
#include <cmath>

#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

#include "e2map_planner_ros/recovery_behavior.hpp"

namespace e2map
{

/// Clears the named costmap layers (default: the obstacle layer), as move_base's
/// clear_costmap_recovery: obstacles that are no longer there stop blocking the plan.
class ClearCostmapRecovery : public RecoveryBehavior
{
public:
  void initialize(const std::string& name, const ros::NodeHandle& pnh) override
  {
    name_ = name;
    pnh.param("layers", layers_, std::vector<std::string>{"obstacle_layer"});
  }
  OutcomeResult run(const RecoveryContext& context) override
  {
    const std::string problem = context.clearLayers(layers_);
    if (!problem.empty())
      return OutcomeResult::failure(Outcome::kControlFailure, name_ + ": " + problem);
    return OutcomeResult::success(name_ + ": cleared " + std::to_string(layers_.size()) + " layer(s)");
  }

private:
  std::string name_;
  std::vector<std::string> layers_;
};

/// Turns in place by `angle` [rad] at `angular_speed` [rad/s] (rotate_recovery): lets the
/// sensors see around the robot. Does not check the footprint for collisions.
class RotateRecovery : public RecoveryBehavior
{
public:
  void initialize(const std::string& name, const ros::NodeHandle& pnh) override
  {
    name_ = name;
    pnh.param("angular_speed", speed_, 1.0);
    pnh.param("angle", angle_, 2.0 * M_PI);
    pnh.param("frequency", frequency_, 10.0);
    speed_ = std::isfinite(speed_) && speed_ > 0.0 ? speed_ : 1.0;
    frequency_ = std::isfinite(frequency_) && frequency_ > 0.0 ? frequency_ : 10.0;
  }
  OutcomeResult run(const RecoveryContext& context) override
  {
    const ros::Time end = ros::Time::now() + ros::Duration(std::fabs(angle_) / speed_);
    ros::Rate rate(frequency_);
    while (ros::Time::now() < end && context.keepGoing())
    {
      context.drive(0.0, std::copysign(speed_, angle_));
      rate.sleep();
    }
    context.drive(0.0, 0.0);
    return OutcomeResult::success(name_ + ": rotated in place");
  }

private:
  std::string name_;
  double speed_ = 1.0, angle_ = 2.0 * M_PI, frequency_ = 10.0;
};

/// Drives straight back `distance` [m] at `speed` [m/s], giving up after `timeout` [s].
/// Does not check the footprint for collisions behind the robot.
class BackUpRecovery : public RecoveryBehavior
{
public:
  void initialize(const std::string& name, const ros::NodeHandle& pnh) override
  {
    name_ = name;
    pnh.param("speed", speed_, 0.1);
    pnh.param("distance", distance_, 0.2);
    pnh.param("timeout", timeout_, 5.0);
    speed_ = std::isfinite(speed_) && speed_ > 0.0 ? speed_ : 0.1;
  }
  OutcomeResult run(const RecoveryContext& context) override
  {
    NavPose2D start, now;
    if (!context.robotPose(start))
      return OutcomeResult::failure(Outcome::kControlTfError, name_ + ": no robot pose");
    const ros::Time end = ros::Time::now() + ros::Duration(timeout_);
    ros::Rate rate(10.0);
    double moved = 0.0;
    while (moved < distance_ && ros::Time::now() < end && context.keepGoing())
    {
      context.drive(-speed_, 0.0);
      rate.sleep();
      if (context.robotPose(now))
        moved = std::hypot(now.x - start.x, now.y - start.y);
    }
    context.drive(0.0, 0.0);
    if (moved < distance_)
      return OutcomeResult::failure(Outcome::kRobotStuck, name_ + ": backed up only " + std::to_string(moved) + " m");
    return OutcomeResult::success(name_ + ": backed up " + std::to_string(moved) + " m");
  }

private:
  std::string name_;
  double speed_ = 0.1, distance_ = 0.2, timeout_ = 5.0;
};

}  // namespace e2map

PLUGINLIB_EXPORT_CLASS(e2map::ClearCostmapRecovery, e2map::RecoveryBehavior)
PLUGINLIB_EXPORT_CLASS(e2map::RotateRecovery, e2map::RecoveryBehavior)
PLUGINLIB_EXPORT_CLASS(e2map::BackUpRecovery, e2map::RecoveryBehavior)
