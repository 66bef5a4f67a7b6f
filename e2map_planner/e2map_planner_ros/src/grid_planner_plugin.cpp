#include "e2map_planner_ros/grid_planner_plugin.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2/utils.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include "e2map_planner/astar.hpp"
#include "e2map_planner/dstar_lite.hpp"
#include "e2map_planner/ompl_planner.hpp"

namespace e2map
{
namespace
{
Outcome toOutcome(PlanStatus status)
{
  switch (status)
  {
    case PlanStatus::kOk:
      return Outcome::kOk;
    case PlanStatus::kStartBlocked:
      return Outcome::kInvalidStart;
    case PlanStatus::kGoalBlocked:
      return Outcome::kInvalidGoal;
    case PlanStatus::kStartOutOfMap:
    case PlanStatus::kGoalOutOfMap:
      return Outcome::kPlanOutOfMap;
    case PlanStatus::kNoPath:
      return Outcome::kNoPathFound;
    case PlanStatus::kNoMap:
      return Outcome::kPlanMapError;
    case PlanStatus::kInvalidInput:
      return Outcome::kPlanFailure;
  }
  return Outcome::kPlanFailure;
}

bool finitePose(const geometry_msgs::PoseStamped& p)
{
  const auto& q = p.pose.orientation;
  return std::isfinite(p.pose.position.x) && std::isfinite(p.pose.position.y) && std::isfinite(q.x) &&
         std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w);
}

/// The integer parameter `key` of nh (`fallback` when unset); throws naming the parameter,
/// with `note` appended, when it is negative.
int nonNegativeIntParam(const ros::NodeHandle& nh, const std::string& key, int fallback, const std::string& note)
{
  int value = fallback;
  nh.param(key, value, value);
  if (value < 0)
  {
    throw std::runtime_error(nh.getNamespace() + "/" + key + " must be >= 0" + note);
  }
  return value;
}

/// Throws the status message, prefixed with the parameter namespace, when `status` failed.
void throwUnlessOk(const ros::NodeHandle& nh, const Result<PlanStatus>& status)
{
  if (!status.ok())
  {
    throw std::runtime_error(nh.getNamespace() + ": " + status.message);
  }
}

geometry_msgs::Quaternion yawToQuaternion(double yaw)
{
  tf2::Quaternion q;
  q.setRPY(0.0, 0.0, yaw);
  return tf2::toMsg(q);
}

/// Points -> stamped poses in `frame`, each heading towards the next point (a repeated point
/// keeps the previous heading), the last one with `last_orientation`.
std::vector<geometry_msgs::PoseStamped> headingsAlong(const std::vector<std::pair<double, double>>& xy,
                                                      const std::string& frame,
                                                      const geometry_msgs::Quaternion& last_orientation)
{
  const ros::Time stamp = ros::Time::now();
  std::vector<geometry_msgs::PoseStamped> plan(xy.size());
  double yaw = 0.0;
  for (std::size_t i = 0; i < xy.size(); ++i)
  {
    geometry_msgs::PoseStamped& p = plan[i];
    p.header.frame_id = frame;
    p.header.stamp = stamp;
    p.pose.position.x = xy[i].first;
    p.pose.position.y = xy[i].second;
    if (i + 1 < xy.size())
    {
      const double dx = xy[i + 1].first - xy[i].first;
      const double dy = xy[i + 1].second - xy[i].second;
      yaw = (dx == 0.0 && dy == 0.0) ? yaw : std::atan2(dy, dx);
      p.pose.orientation = yawToQuaternion(yaw);
    }
    else
    {
      p.pose.orientation = last_orientation;
    }
  }
  return plan;
}

}  // namespace

GridPlannerPlugin::~GridPlannerPlugin() = default;

void GridPlannerPlugin::initialize(const std::string& name, CostmapView* costmap)
{
  if (!costmap)
  {
    throw std::runtime_error(name + ": initialize() needs a costmap");
  }
  name_ = name;
  costmap_ = costmap;
  ros::NodeHandle nh("~/" + name);
  PlannerConfig config;
  nh.param("cost_weight", config.cost_weight, config.cost_weight);
  nh.param("lethal_cost", config.lethal_cost, config.lethal_cost);
  nh.param("allow_unknown", config.allow_unknown, config.allow_unknown);
  nh.param("unknown_cost", config.unknown_cost, config.unknown_cost);
  nh.param("replan_fraction", config.replan_fraction, config.replan_fraction);
  nh.param("goal_vicinity_cells", config.goal_vicinity_cells, config.goal_vicinity_cells);
  nh.param("repair_budget_fraction", config.repair_budget_fraction, config.repair_budget_fraction);
  config.max_expansions = static_cast<std::size_t>(
      nonNegativeIntParam(nh, "max_expansions", static_cast<int>(config.max_expansions), " (0 = unlimited)"));
  nh.param("start_tolerance", start_tolerance_, start_tolerance_);
  if (!(start_tolerance_ >= 0.0) || !std::isfinite(start_tolerance_))
  {
    throw std::runtime_error(nh.getNamespace() + "/start_tolerance must be a finite number >= 0 m");
  }
  planner_ = createPlanner();
  throwUnlessOk(nh, planner_->setConfig(config));
  configurePlanner(nh, *planner_);
  using Server = dynamic_reconfigure::Server<e2map_planner_ros::GridPlannerConfig>;
  dsrv_ = std::make_unique<Server>(reconfigure_server_mutex_, nh);
  e2map_planner_ros::GridPlannerConfig initial;
  initial.cost_weight = config.cost_weight;
  dsrv_->updateConfig(initial);
  dsrv_->setCallback([this](e2map_planner_ros::GridPlannerConfig& c, std::uint32_t level) { reconfigure(c, level); });
  ROS_INFO("%s: %s planner, cost_weight %.2f, lethal_cost %d, allow_unknown %s", name_.c_str(),
           planner_->name().c_str(), config.cost_weight, config.lethal_cost, config.allow_unknown ? "true" : "false");
}

void GridPlannerPlugin::reconfigure(e2map_planner_ros::GridPlannerConfig& config, std::uint32_t /*level*/)
{
  std::lock_guard<std::mutex> lock(reconfigure_mutex_);
  pending_cost_weight_ = config.cost_weight;
}

void GridPlannerPlugin::applyPendingConfig()
{
  std::optional<double> weight;
  {
    std::lock_guard<std::mutex> lock(reconfigure_mutex_);
    weight.swap(pending_cost_weight_);
  }
  if (!weight || *weight == planner_->config().cost_weight)
  {
    return;
  }
  PlannerConfig config = planner_->config();
  config.cost_weight = *weight;
  const Result<PlanStatus> status = planner_->setConfig(config);
  if (status.ok())
  {
    ROS_INFO("%s: cost_weight %.3f", name_.c_str(), *weight);
  }
  else
  {
    ROS_WARN("%s: cost_weight %.3f refused: %s", name_.c_str(), *weight, status.message.c_str());
  }
}

bool GridPlannerPlugin::nearestPassable(const Cell& c, double radius, Cell& out) const
{
  const costmap::Costmap2D& grid = planner_->grid();
  const PlannerConfig& config = planner_->config();
  if (grid.inside(c.x, c.y) && GridCostModel::passableValue(grid.cost(c.x, c.y), config))
  {
    out = c;
    return true;
  }
  const int r = static_cast<int>(std::floor(radius / grid.resolution() + 1e-9));
  double best = std::numeric_limits<double>::infinity();
  for (int dy = -r; dy <= r; ++dy)
  {
    for (int dx = -r; dx <= r; ++dx)
    {
      const double d2 = static_cast<double>(dx * dx + dy * dy);
      // Strictly nearer wins; ties keep the first in row order (deterministic).
      if (d2 > static_cast<double>(r * r) || d2 >= best)
      {
        continue;
      }
      const Cell n{c.x + dx, c.y + dy};
      if (grid.inside(n.x, n.y) && GridCostModel::passableValue(grid.cost(n.x, n.y), config))
      {
        best = d2;
        out = n;
      }
    }
  }
  return std::isfinite(best);
}

Outcome GridPlannerPlugin::checkRequest(const geometry_msgs::PoseStamped& start, const geometry_msgs::PoseStamped& goal,
                                        std::string& message) const
{
  if (!planner_ || !costmap_)
  {
    message = "planner plugin used before initialize()";
    return Outcome::kPlanNotInitialized;
  }
  if (!finitePose(start) || !finitePose(goal))
  {
    message = "start or goal pose is not finite";
    return Outcome::kPlanFailure;
  }
  const std::string& frame = costmap_->globalFrame();
  if ((!start.header.frame_id.empty() && start.header.frame_id != frame) ||
      (!goal.header.frame_id.empty() && goal.header.frame_id != frame))
  {
    message = "start and goal must be in the costmap frame '" + frame + "' (got '" + start.header.frame_id + "' and '" +
              goal.header.frame_id + "')";
    return Outcome::kPlanTfError;
  }
  return Outcome::kOk;
}

Outcome GridPlannerPlugin::feedCostmap(std::string& message)
{
  applyPendingConfig();
  std::shared_ptr<const costmap::Costmap2D> snapshot = costmap_->snapshot();
  if (!snapshot)
  {
    message = "no costmap yet (waiting for the map)";
    return Outcome::kPlanMapError;
  }
  if (snapshot != fed_)
  {
    // Same geometry: only the changed cells reach the core (D* Lite repairs from them).
    const Result<PlanStatus> status = planner_->updateMap(*snapshot);
    if (!status.ok())
    {
      message = "costmap refused by the planner: " + status.message;
      return Outcome::kPlanMapError;
    }
    fed_ = snapshot;
  }
  return Outcome::kOk;
}

Outcome GridPlannerPlugin::toCell(const geometry_msgs::PoseStamped& pose, const char* what, Cell& cell,
                                  std::string& message) const
{
  if (!worldToCell(planner_->grid().geometry(), pose.pose.position.x, pose.pose.position.y, cell))
  {
    message = std::string(what) + " (" + std::to_string(pose.pose.position.x) + ", " +
              std::to_string(pose.pose.position.y) + ") is outside the costmap";
    return Outcome::kPlanOutOfMap;
  }
  return Outcome::kOk;
}

Outcome GridPlannerPlugin::freeEndpoints(const Cell& start_cell, const Cell& goal_cell, double tolerance,
                                         Cell& free_start, Cell& free_goal, std::string& message) const
{
  const costmap::Costmap2D& grid = planner_->grid();
  if (!nearestPassable(start_cell, start_tolerance_, free_start))
  {
    message = "start cell (" + std::to_string(start_cell.x) + ", " + std::to_string(start_cell.y) +
              ") is blocked (cost " + std::to_string(grid.cost(start_cell.x, start_cell.y)) +
              ") and no free cell lies within start_tolerance";
    return Outcome::kInvalidStart;
  }
  if (!nearestPassable(goal_cell, tolerance, free_goal))
  {
    message = "goal cell (" + std::to_string(goal_cell.x) + ", " + std::to_string(goal_cell.y) + ") is blocked (cost " +
              std::to_string(grid.cost(goal_cell.x, goal_cell.y)) + ")" +
              (tolerance > 0.0 ? " and no free cell lies within the tolerance" : "");
    return Outcome::kInvalidGoal;
  }
  return Outcome::kOk;
}

Outcome GridPlannerPlugin::runCore(const Cell& from, const Cell& to, PlanResult& result, std::string& message)
{
  try
  {
    result = planner_->plan(from, to);
  }
  catch (const std::exception& e)
  {
    message = std::string("planner exception: ") + e.what();
    return Outcome::kPlanInternalError;
  }
  if (!result.ok())
  {
    message = std::string(toString(result.code)) + ": " + result.message;
    return toOutcome(result.code);
  }
  if (result.path.empty())
  {
    message = "the planner returned an empty path";
    return Outcome::kEmptyPath;
  }
  return Outcome::kOk;
}

std::vector<geometry_msgs::PoseStamped> GridPlannerPlugin::toPoses(const std::vector<Cell>& cells,
                                                                   const geometry_msgs::PoseStamped& start,
                                                                   const geometry_msgs::PoseStamped& goal,
                                                                   bool goal_moved, const Cell& free_goal) const
{
  // Cells -> points: the exact start first, cell centres, the (possibly moved) goal last.
  const costmap::Costmap2D& grid = planner_->grid();
  std::vector<std::pair<double, double>> xy;
  xy.reserve(cells.size() + 2);
  xy.emplace_back(start.pose.position.x, start.pose.position.y);
  double wx = 0.0;
  double wy = 0.0;
  for (std::size_t i = 1; i + 1 < cells.size(); ++i)
  {
    cellToWorld(grid.geometry(), cells[i], wx, wy);
    xy.emplace_back(wx, wy);
  }
  if (goal_moved)
  {
    cellToWorld(grid.geometry(), free_goal, wx, wy);
    xy.emplace_back(wx, wy);
  }
  else
  {
    xy.emplace_back(goal.pose.position.x, goal.pose.position.y);
  }
  if (xy.size() == 1)
  {
    xy.push_back(xy.front());
  }
  return headingsAlong(xy, costmap_->globalFrame(), goal.pose.orientation);
}

Outcome GridPlannerPlugin::makePlan(const geometry_msgs::PoseStamped& start, const geometry_msgs::PoseStamped& goal,
                                    double tolerance, std::vector<geometry_msgs::PoseStamped>& plan, double& cost,
                                    std::string& message)
{
  plan.clear();
  cost = 0.0;
  if (!std::isfinite(tolerance) || tolerance < 0.0)
  {
    tolerance = 0.0;
  }
  Cell start_cell;
  Cell goal_cell;
  Cell free_start;
  Cell free_goal;
  PlanResult result;
  Outcome code = checkRequest(start, goal, message);
  if (code == Outcome::kOk)
    code = feedCostmap(message);
  if (code == Outcome::kOk)
    code = toCell(start, "start", start_cell, message);
  if (code == Outcome::kOk)
    code = toCell(goal, "goal", goal_cell, message);
  if (code == Outcome::kOk)
    code = freeEndpoints(start_cell, goal_cell, tolerance, free_start, free_goal, message);
  if (code == Outcome::kOk)
    code = runCore(free_start, free_goal, result, message);
  if (code != Outcome::kOk)
  {
    return code;
  }
  last_repaired_ = result.repaired;
  cost = result.cost;
  plan = toPoses(result.path, start, goal, !(free_goal == goal_cell), free_goal);
  message = result.repaired ? "repaired" : "planned";
  return Outcome::kOk;
}

std::unique_ptr<GridPlanner> DStarPlannerPlugin::createPlanner()
{
  return std::make_unique<DStarLite>();
}

std::unique_ptr<GridPlanner> AStarPlannerPlugin::createPlanner()
{
  return std::make_unique<AStar>();
}

std::unique_ptr<GridPlanner> OmplPlannerPlugin::createPlanner()
{
  return std::make_unique<OmplPlanner>();
}

void OmplPlannerPlugin::configurePlanner(const ros::NodeHandle& nh, GridPlanner& planner)
{
  auto& ompl_planner = static_cast<OmplPlanner&>(planner);
  OmplPlannerConfig config;
  nh.param("planner", config.planner, config.planner);
  nh.param("time_limit", config.time_limit_s, config.time_limit_s);
  nh.param("range", config.range_m, config.range_m);
  nh.param("goal_bias", config.goal_bias, config.goal_bias);
  config.seed = static_cast<std::uint32_t>(nonNegativeIntParam(nh, "seed", static_cast<int>(config.seed), ""));
  throwUnlessOk(nh, ompl_planner.setOmplConfig(config));
}

}  // namespace e2map

PLUGINLIB_EXPORT_CLASS(e2map::DStarPlannerPlugin, e2map::GlobalPlanner)
PLUGINLIB_EXPORT_CLASS(e2map::AStarPlannerPlugin, e2map::GlobalPlanner)
PLUGINLIB_EXPORT_CLASS(e2map::OmplPlannerPlugin, e2map::GlobalPlanner)
