#pragma once
// Recovery behaviours of e2map_navigation (the role of move_base's nav_core::RecoveryBehavior):
// pluginlib plugins (base class e2map::RecoveryBehavior, planner_plugins.xml) that the node
// runs in the order of its ~recovery_behaviors list when a goal's planner or controller
// patience expires or the robot is stuck (no progress for ~progress_timeout), at most
// ~max_recoveries times per goal. They act through a RecoveryContext only (velocity
// commands, the robot pose, clearing costmap layers), so they run without the node.

#include <functional>
#include <string>
#include <vector>

#include <ros/node_handle.h>

#include "e2map_planner/navigation_supervisor.hpp"
#include "e2map_planner/outcome.hpp"

namespace e2map
{

/// What a recovery behaviour may do.
struct RecoveryContext
{
  std::function<void(double vx, double wz)> drive;  ///< publish a velocity command [m/s, rad/s]
  std::function<bool(NavPose2D& pose)> robotPose;   ///< robot pose in the global frame; false if unknown
  std::function<std::string(const std::vector<std::string>& layers)> clearLayers;  ///< "" or why not
  std::function<bool()> keepGoing;  ///< false: stop at once (node shutting down)
};

/// Base class of the recovery plugins.
class RecoveryBehavior
{
public:
  virtual ~RecoveryBehavior() = default;
  /// Called once after loading; the parameters live under `pnh` (~<name>/).
  virtual void initialize(const std::string& name, const ros::NodeHandle& pnh) = 0;
  /// Runs the behaviour to its end (blocking); kOk, or the reason it could not.
  virtual OutcomeResult run(const RecoveryContext& context) = 0;
};

}  // namespace e2map
