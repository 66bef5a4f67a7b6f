#pragma once
// Local controller plugin interface of the e2map_navigation node, in the shape of
// nav_core's BaseLocalPlanner with move_base_flex's outcome codes (ros/outcome.hpp).
// Plugin: e2map_planner/MppiController (MPPI, Williams et al. 2017).

#include <string>
#include <vector>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>

#include "e2map_planner/outcome.hpp"
#include "e2map_planner_ros/costmap_view.hpp"

namespace e2map
{

/// Base class of local controller plugins (pluginlib base class e2map::LocalController).
class LocalController
{
public:
  virtual ~LocalController() = default;

  /// Called once after loading; parameters under ~<name>/. `costmap` outlives the plugin.
  virtual void initialize(const std::string& name, CostmapView* costmap) = 0;

  /// Hands over a new global plan (global frame). Keeps the warm start when the plan only
  /// got repaired. False (and the previous plan stays) when the plan is empty or malformed.
  virtual bool setPlan(const std::vector<geometry_msgs::PoseStamped>& plan) = 0;

  /// One control cycle: from the robot pose (global frame) and its measured body velocity,
  /// computes the velocity command. Returns Outcome::kOk, or kNoValidCmd / kCollision /
  /// kInvalidPath / kControlInternalError with a message (cmd is then zero).
  virtual Outcome computeVelocityCommands(const geometry_msgs::PoseStamped& pose, const geometry_msgs::Twist& velocity,
                                          geometry_msgs::Twist& cmd, std::string& message) = 0;

  /// The controller's predicted trajectory of the last cycle (global frame, may be empty).
  virtual std::vector<geometry_msgs::PoseStamped> localPlan() const { return {}; }

  /// Forgets the warm start and any state of the current goal (after a goal ends).
  virtual void reset() {}

protected:
  LocalController() = default;
};

}  // namespace e2map
