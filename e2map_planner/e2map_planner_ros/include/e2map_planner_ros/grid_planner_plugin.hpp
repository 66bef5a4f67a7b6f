#pragma once
// Global planner plugins wrapping the ROS-free grid planners of e2map_planner:
//   e2map_planner/DStarPlanner  D* Lite (Koenig & Likhachev, AAAI 2002), incremental: only the
//                               cells that changed between two costmap snapshots are fed back
//   e2map_planner/AStarPlanner  A* (same edge cost, from scratch every time)
//   e2map_planner/OmplPlanner   OMPL RRT* / Informed RRT* / PRM* with a cost-map objective
// In E2Map (Kim et al. 2024, Sec. III-C) the emotion cost of the layered costmap is the cost.

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <boost/thread/recursive_mutex.hpp>
#include <dynamic_reconfigure/server.h>
#include <e2map_planner_ros/GridPlannerConfig.h>
#include <ros/ros.h>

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
  /// max_expansions) plus start_tolerance (m), and serves dynamic_reconfigure
  /// (cfg/GridPlanner.cfg: cost_weight) under ~<name>/. Throws std::runtime_error on invalid
  /// values.
  void initialize(const std::string& name, CostmapView* costmap) override;

  /// See GlobalPlanner::makePlan. Outcomes: kOk, kInvalidStart, kInvalidGoal, kPlanOutOfMap,
  /// kNoPathFound, kPlanMapError, kPlanNotInitialized, kPlanFailure, kPlanTfError.
  /// A cost_weight changed through dynamic_reconfigure takes effect at the next call.
  Outcome makePlan(const geometry_msgs::PoseStamped& start, const geometry_msgs::PoseStamped& goal, double tolerance,
                   std::vector<geometry_msgs::PoseStamped>& plan, double& cost, std::string& message) override;

  /// The wrapped core planner (for tests).
  const GridPlanner& core() const { return *planner_; }
  /// Whether the last successful plan was repaired incrementally (D* Lite only).
  bool lastRepaired() const { return last_repaired_; }

protected:
  /// Creates the core planner (called once by initialize()).
  virtual std::unique_ptr<GridPlanner> createPlanner() = 0;
  /// Reads planner-specific parameters after the common ones; throws std::runtime_error.
  virtual void configurePlanner(const ros::NodeHandle& nh, GridPlanner& planner)
  {
    (void)nh;
    (void)planner;
  }

private:
  /// Nearest passable cell to `c` within `radius` m (c itself if passable); false if none.
  bool nearestPassable(const Cell& c, double radius, Cell& out) const;
  /// Initialisation, finite poses, frames; kOk or the failure with `message`.
  Outcome checkRequest(const geometry_msgs::PoseStamped& start, const geometry_msgs::PoseStamped& goal,
                       std::string& message) const;
  /// Applies a reconfigured cost_weight and hands a new costmap snapshot to the core.
  Outcome feedCostmap(std::string& message);
  /// The cell of `pose` (`what` names it in the message); kPlanOutOfMap outside the grid.
  Outcome toCell(const geometry_msgs::PoseStamped& pose, const char* what, Cell& cell, std::string& message) const;
  /// Free start (within start_tolerance) and goal (within `tolerance`) cells.
  Outcome freeEndpoints(const Cell& start_cell, const Cell& goal_cell, double tolerance, Cell& free_start,
                        Cell& free_goal, std::string& message) const;
  /// Runs the core planner; kOk with a non-empty path, else the failure.
  Outcome runCore(const Cell& from, const Cell& to, PlanResult& result, std::string& message);
  /// The planned cells as poses (exact start, cell centres, goal or the moved goal cell).
  std::vector<geometry_msgs::PoseStamped> toPoses(const std::vector<Cell>& cells,
                                                  const geometry_msgs::PoseStamped& start,
                                                  const geometry_msgs::PoseStamped& goal, bool goal_moved,
                                                  const Cell& free_goal) const;
  /// dynamic_reconfigure callback (ROS callback thread): stores the new cost_weight.
  void reconfigure(e2map_planner_ros::GridPlannerConfig& config, std::uint32_t level);
  /// Hands a stored cost_weight to the core (planner thread).
  void applyPendingConfig();

  CostmapView* costmap_{nullptr};
  std::unique_ptr<GridPlanner> planner_;
  std::shared_ptr<const costmap::Costmap2D> fed_;  // the snapshot the core planner holds
  std::mutex reconfigure_mutex_;
  std::optional<double> pending_cost_weight_;  // set by reconfigure(), applied by makePlan()
  boost::recursive_mutex reconfigure_server_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<e2map_planner_ros::GridPlannerConfig>> dsrv_;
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
