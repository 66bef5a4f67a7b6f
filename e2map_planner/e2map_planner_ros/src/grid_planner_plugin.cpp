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
std::uint32_t toOutcome(PlanStatus status)
{
  switch (status)
  {
    case PlanStatus::kOk: return outcome::SUCCESS;
    case PlanStatus::kStartBlocked: return outcome::INVALID_START;
    case PlanStatus::kGoalBlocked: return outcome::INVALID_GOAL;
    case PlanStatus::kStartOutOfMap:
    case PlanStatus::kGoalOutOfMap: return outcome::PLAN_OUT_OF_MAP;
    case PlanStatus::kNoPath: return outcome::NO_PATH_FOUND;
    case PlanStatus::kNoMap: return outcome::PLAN_MAP_ERROR;
    case PlanStatus::kInvalidInput: return outcome::PLAN_FAILURE;
  }
  return outcome::PLAN_FAILURE;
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
}  // namespace

GridPlannerPlugin::~GridPlannerPlugin() = default;

void GridPlannerPlugin::initialize(const std::string& name, NavigationCostmap* costmap)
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
  ROS_INFO("%s: %s planner, cost_weight %.2f, lethal_cost %d, allow_unknown %s", name_.c_str(),
           planner_->name().c_str(), config.cost_weight, config.lethal_cost, config.allow_unknown ? "true" : "false");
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
      const Cell n{ c.x + dx, c.y + dy };
      if (grid.inside(n.x, n.y) && GridCostModel::passableValue(grid.cost(n.x, n.y), config))
      {
        best = d2;
        out = n;
      }
    }
  }
  return std::isfinite(best);
}

std::uint32_t GridPlannerPlugin::makePlan(const geometry_msgs::PoseStamped& start,
                                          const geometry_msgs::PoseStamped& goal, double tolerance,
                                          std::vector<geometry_msgs::PoseStamped>& plan, double& cost,
                                          std::string& message)
{
  plan.clear();
  cost = 0.0;
  if (!planner_ || !costmap_)
  {
    message = "planner plugin used before initialize()";
    return outcome::PLAN_NOT_INITIALIZED;
  }
  if (!finitePose(start) || !finitePose(goal))
  {
    message = "start or goal pose is not finite";
    return outcome::PLAN_FAILURE;
  }
  if (!std::isfinite(tolerance) || tolerance < 0.0)
  {
    tolerance = 0.0;
  }
  const std::string& frame = costmap_->globalFrame();
  if ((!start.header.frame_id.empty() && start.header.frame_id != frame) ||
      (!goal.header.frame_id.empty() && goal.header.frame_id != frame))
  {
    message = "start and goal must be in the costmap frame '" + frame + "' (got '" + start.header.frame_id + "' and '" +
              goal.header.frame_id + "')";
    return outcome::PLAN_TF_ERROR;
  }
  std::shared_ptr<const costmap::Costmap2D> snapshot = costmap_->snapshot();
  if (!snapshot)
  {
    message = "no costmap yet (waiting for the map)";
    return outcome::PLAN_MAP_ERROR;
  }
  if (snapshot != fed_)
  {
    // Same geometry: only the changed cells reach the core (D* Lite repairs from them).
    const Result<PlanStatus> status = planner_->updateMap(*snapshot);
    if (!status.ok())
    {
      message = "costmap refused by the planner: " + status.message;
      return outcome::PLAN_MAP_ERROR;
    }
    fed_ = snapshot;
  }
  const costmap::Costmap2D& grid = planner_->grid();
  Cell start_cell;
  Cell goal_cell;
  if (!worldToCell(grid.geometry(), start.pose.position.x, start.pose.position.y, start_cell))
  {
    message = "start (" + std::to_string(start.pose.position.x) + ", " + std::to_string(start.pose.position.y) +
              ") is outside the costmap";
    return outcome::PLAN_OUT_OF_MAP;
  }
  if (!worldToCell(grid.geometry(), goal.pose.position.x, goal.pose.position.y, goal_cell))
  {
    message = "goal (" + std::to_string(goal.pose.position.x) + ", " + std::to_string(goal.pose.position.y) +
              ") is outside the costmap";
    return outcome::PLAN_OUT_OF_MAP;
  }
  Cell free_start;
  if (!nearestPassable(start_cell, start_tolerance_, free_start))
  {
    message = "start cell (" + std::to_string(start_cell.x) + ", " + std::to_string(start_cell.y) +
              ") is blocked (cost " + std::to_string(grid.cost(start_cell.x, start_cell.y)) +
              ") and no free cell lies within start_tolerance";
    return outcome::INVALID_START;
  }
  Cell free_goal;
  if (!nearestPassable(goal_cell, tolerance, free_goal))
  {
    message = "goal cell (" + std::to_string(goal_cell.x) + ", " + std::to_string(goal_cell.y) +
              ") is blocked (cost " + std::to_string(grid.cost(goal_cell.x, goal_cell.y)) +
              ")" + (tolerance > 0.0 ? " and no free cell lies within the tolerance" : "");
    return outcome::INVALID_GOAL;
  }
  PlanResult result;
  try
  {
    result = planner_->plan(free_start, free_goal);
  }
  catch (const std::exception& e)
  {
    message = std::string("planner exception: ") + e.what();
    return outcome::PLAN_INTERNAL_ERROR;
  }
  if (!result.ok())
  {
    message = std::string(toString(result.code)) + ": " + result.message;
    return toOutcome(result.code);
  }
  if (result.path.empty())
  {
    message = "the planner returned an empty path";
    return outcome::EMPTY_PATH;
  }
  last_repaired_ = result.repaired;
  cost = result.cost;

  // Cells -> poses: the exact start first, cell centres, the (possibly moved) goal last.
  std::vector<std::pair<double, double>> xy;
  xy.reserve(result.path.size() + 2);
  xy.emplace_back(start.pose.position.x, start.pose.position.y);
  for (std::size_t i = 1; i + 1 < result.path.size(); ++i)
  {
    double wx = 0.0;
    double wy = 0.0;
    cellToWorld(grid.geometry(), result.path[i], wx, wy);
    xy.emplace_back(wx, wy);
  }
  if (free_goal == goal_cell)
  {
    xy.emplace_back(goal.pose.position.x, goal.pose.position.y);
  }
  else
  {
    double wx = 0.0;
    double wy = 0.0;
    cellToWorld(grid.geometry(), free_goal, wx, wy);
    xy.emplace_back(wx, wy);
  }
  if (xy.size() == 1)
  {
    xy.push_back(xy.front());
  }
  const ros::Time stamp = ros::Time::now();
  plan.resize(xy.size());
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
      const double yaw = (dx == 0.0 && dy == 0.0) ? (i > 0 ? tf2::getYaw(plan[i - 1].pose.orientation) : 0.0)
                                                  : std::atan2(dy, dx);
      p.pose.orientation = yawToQuaternion(yaw);
    }
    else
    {
      p.pose.orientation = goal.pose.orientation;
    }
  }
  message = result.repaired ? "repaired" : "planned";
  return outcome::SUCCESS;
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
