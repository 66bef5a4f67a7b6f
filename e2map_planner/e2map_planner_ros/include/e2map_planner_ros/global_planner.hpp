#pragma once
// Global planner plugin interface of the e2map_navigation node, in the shape of nav_core's
// BaseGlobalPlanner with move_base_flex's outcome codes (e2map_planner/outcome.hpp).
// Plugins: e2map_planner/DStarPlanner (D* Lite, Koenig & Likhachev 2002),
// e2map_planner/AStarPlanner, e2map_planner/OmplPlanner (see planner_plugins.xml).

#include <string>
#include <vector>

#include <geometry_msgs/PoseStamped.h>

#include "e2map_planner/outcome.hpp"
#include "e2map_planner_ros/costmap_view.hpp"

namespace e2map
{

/// Base class of global planner plugins (pluginlib base class e2map::GlobalPlanner).
class GlobalPlanner
{
public:
  virtual ~GlobalPlanner() = default;

  /// Called once after loading. `name` is the plugin's instance name: its parameters live
  /// under the node's private namespace ~<name>/. `costmap` outlives the plugin.
  virtual void initialize(const std::string& name, CostmapView* costmap) = 0;

  /// Plans from start to goal (both in the costmap's global frame) on the newest costmap
  /// snapshot. `tolerance` (m, >= 0): a blocked goal may be replaced by the nearest free
  /// cell within this distance (nav_msgs/GetPlan's tolerance). On success returns
  /// Outcome::kOk and fills `plan` (start ... goal, poses with headings along the path, the
  /// last one with the goal's orientation) and `cost` (the planner's path cost); on failure
  /// an outcome code (kInvalidStart, kInvalidGoal, kNoPathFound, kPlanMapError, ...) and a
  /// message, `plan` empty.
  /// Called from one thread at a time (the planner thread).
  virtual Outcome makePlan(const geometry_msgs::PoseStamped& start, const geometry_msgs::PoseStamped& goal,
                           double tolerance, std::vector<geometry_msgs::PoseStamped>& plan, double& cost,
                           std::string& message) = 0;

  /// Asks a running makePlan() to stop early; false when the planner cannot be interrupted.
  virtual bool cancel() { return false; }

protected:
  GlobalPlanner() = default;
};

}  // namespace e2map
