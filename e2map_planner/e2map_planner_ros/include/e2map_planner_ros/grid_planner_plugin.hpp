#pragma once
// Global planner plugins wrapping the ROS-free grid planners of e2map_planner:
//   e2map_planner/DStarPlanner  D* Lite (Koenig & Likhachev, AAAI 2002), incremental: only the
//                               cells that changed between two costmap snapshots are fed back
//   e2map_planner/AStarPlanner  A* (same edge cost, from scratch every time)
//   e2map_planner/OmplPlanner   OMPL RRT* / Informed RRT* / PRM* with a cost-map objective
// In E2Map (Kim et al. 2024, Sec. III-C) the emotion cost of the layered costmap is the cost.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "e2map_planner/grid_planner.hpp"
#include "e2map_planner_ros/global_planner.hpp"

namespace e2map
{

/// Common ROS wrapper of a GridPlanner: parameters, snapshot feeding, pose <-> cell conversion.
class GridPlannerPlugin : public GlobalPlanner
{
public:
  ~GridPlannerPlugin() override;

  /// Reads the PlannerConfig fields from ~<name>/ (cost_weight, lethal_cost, allow_unknown,
  /// unknown_cost, replan_fraction, goal_vicinity_cells, repair_budget_fraction,
  /// max_expansions) plus start_tolerance (m). Throws std::runtime_error on invalid values.
  void initialize(const std::string& name, NavigationCostmap* costmap) override;

  /// See GlobalPlanner::makePlan. Outcomes: SUCCESS, INVALID_START, INVALID_GOAL,
  /// PLAN_OUT_OF_MAP, NO_PATH_FOUND, PLAN_MAP_ERROR, PLAN_NOT_INITIALIZED, PLAN_FAILURE.
  std::uint32_t makePlan(const geometry_msgs::PoseStamped& start, const geometry_msgs::PoseStamped& goal,
                         double tolerance, std::vector<geometry_msgs::PoseStamped>& plan, double& cost,
                         std::string& message) override;

  /// The wrapped core planner (for tests).
  const GridPlanner& core() const { return *planner_; }
  /// Whether the last successful plan was repaired incrementally (D* Lite only).
  bool lastRepaired() const { return last_repaired_; }

protected:
  /// Creates the core planner (called once by initialize()).
  virtual std::unique_ptr<GridPlanner> createPlanner() = 0;
  /// Reads planner-specific parameters after the common ones; throws std::runtime_error.
  virtual void configurePlanner(const ros::NodeHandle& nh, GridPlanner& planner) { (void)nh; (void)planner; }

private:
  /// Nearest passable cell to `c` within `radius` m (c itself if passable); false if none.
  bool nearestPassable(const Cell& c, double radius, Cell& out) const;

  NavigationCostmap* costmap_{nullptr};
  std::unique_ptr<GridPlanner> planner_;
  std::shared_ptr<const costmap::Costmap2D> fed_;  // the snapshot the core planner holds
  double start_tolerance_{0.2};
  bool last_repaired_{false};
  std::string name_;
};

/// D* Lite as a global planner plugin ("e2map_planner/DStarPlanner").
class DStarPlannerPlugin : public GridPlannerPlugin
{
protected:
  std::unique_ptr<GridPlanner> createPlanner() override;
};

/// A* as a global planner plugin ("e2map_planner/AStarPlanner").
class AStarPlannerPlugin : public GridPlannerPlugin
{
protected:
  std::unique_ptr<GridPlanner> createPlanner() override;
};

/// OMPL planner plugin ("e2map_planner/OmplPlanner"). Extra parameters under ~<name>/:
/// planner ("rrtstar", "informed_rrtstar", "prmstar"), time_limit (s), range (m),
/// goal_bias (0..1), seed (0 = random).
class OmplPlannerPlugin : public GridPlannerPlugin
{
protected:
  std::unique_ptr<GridPlanner> createPlanner() override;
  void configurePlanner(const ros::NodeHandle& nh, GridPlanner& planner) override;
};

}  // namespace e2map
