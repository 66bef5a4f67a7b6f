#include "e2map_planner/navigation_supervisor.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

namespace e2map
{
namespace
{
bool positive(double v)
{
  return std::isfinite(v) && v > 0.0;
}
bool nonNegative(double v)
{
  return std::isfinite(v) && v >= 0.0;
}

/// Smallest signed difference b - a of two angles, in [-pi, pi].
double angleDiff(double a, double b)
{
  return std::atan2(std::sin(b - a), std::cos(b - a));
}

/// " (for 5.000000 s, planner_patience)": the suffix of a patience abort.
std::string patienceSuffix(double seconds, const char* parameter)
{
  return " (for " + std::to_string(seconds) + " s, " + parameter + ")";
}
}  // namespace

std::string NavigationSupervisorConfig::validate() const
{
  if (!nonNegative(planner_frequency))
    return "planner_frequency must be >= 0 Hz (0 = on demand)";
  if (!nonNegative(planner_patience))
    return "planner_patience must be >= 0 s";
  if (!nonNegative(controller_patience))
    return "controller_patience must be >= 0 s";
  if (!positive(xy_goal_tolerance))
    return "xy_goal_tolerance must be > 0 m";
  if (!positive(yaw_goal_tolerance))
    return "yaw_goal_tolerance must be > 0 rad";
  if (!nonNegative(replan_distance))
    return "replan_distance must be >= 0 m";
  if (max_recoveries < 0)
    return "max_recoveries must be >= 0";
  if (!std::isfinite(progress_timeout) || progress_timeout < 0.0)
    return "progress_timeout must be >= 0 s";
  if (!std::isfinite(progress_distance) || progress_distance <= 0.0)
    return "progress_distance must be > 0 m";
  return "";
}

std::string toString(NavState state)
{
  switch (state)
  {
    case NavState::kIdle:
      return "idle";
    case NavState::kPlanning:
      return "planning";
    case NavState::kControlling:
      return "controlling";
    case NavState::kSucceeded:
      return "succeeded";
    case NavState::kAborted:
      return "aborted";
    case NavState::kPreempted:
      return "preempted";
  }
  return "unknown";
}

std::string toString(ReplanReason reason)
{
  switch (reason)
  {
    case ReplanReason::kNone:
      return "none";
    case ReplanReason::kNewGoal:
      return "new_goal";
    case ReplanReason::kMapChanged:
      return "map_changed";
    case ReplanReason::kPeriodic:
      return "periodic";
    case ReplanReason::kPathBlocked:
      return "path_blocked";
    case ReplanReason::kPlanFailing:
      return "plan_failing";
    case ReplanReason::kRecovered:
      return "recovered";
  }
  return "unknown";
}

std::string GoalEnding::statusText() const
{
  return mbfName(result.code) + ": " + result.message;
}

NavigationSupervisor::NavigationSupervisor(const NavigationSupervisorConfig& config) : config_(config)
{
}

// ---------------------------------------------------------------------------------------------
// Goals

std::uint64_t NavigationSupervisor::setGoal(const NavPose2D& goal, double now, std::optional<GoalEnding>* preempted)
{
  std::optional<GoalEnding> ended;
  if (active())
  {
    ended = finish(GoalEnd::kPreempted, OutcomeResult::failure(Outcome::kControlCanceled, "preempted by a new goal"));
  }
  if (preempted)
  {
    *preempted = std::move(ended);
  }
  ++id_;
  goal_ = goal;
  state_ = NavState::kPlanning;
  pending_ = ReplanReason::kNewGoal;
  plan_failing_ = false;
  last_plan_ok_ = now;
  last_plan_attempt_ = now;
  last_control_ok_ = now;
  recoveries_ = 0;
  progress_set_ = false;
  path_.clear();
  near_path_.clear();
  ++path_version_;
  return id_;
}

std::optional<GoalEnding> NavigationSupervisor::cancel(const std::string& message)
{
  if (!active())
  {
    return std::nullopt;
  }
  return finish(GoalEnd::kPreempted, OutcomeResult::failure(Outcome::kControlCanceled, message));
}

std::optional<GoalEnding> NavigationSupervisor::abort(const OutcomeResult& failure)
{
  if (!active())
  {
    return std::nullopt;
  }
  return finish(GoalEnd::kAborted, failure);
}

GoalEnding NavigationSupervisor::finish(GoalEnd end, const OutcomeResult& result)
{
  switch (end)
  {
    case GoalEnd::kSucceeded:
      state_ = NavState::kSucceeded;
      break;
    case GoalEnd::kAborted:
      state_ = NavState::kAborted;
      break;
    case GoalEnd::kPreempted:
      state_ = NavState::kPreempted;
      break;
  }
  last_result_ = result;
  pending_ = ReplanReason::kNone;
  path_.clear();
  near_path_.clear();
  ++path_version_;
  return GoalEnding{id_, end, result};
}

std::optional<GoalEnding> NavigationSupervisor::expire(double now, const OutcomeResult& failure,
                                                       const std::string& suffix)
{
  if (recovery_ && recoveries_ < config_.max_recoveries)
  {
    ++recoveries_;
    if (recovery_(RecoveryRequest{id_, failure, recoveries_}))
    {
      last_plan_ok_ = now;
      last_control_ok_ = now;
      progress_set_ = false;
      pending_ = ReplanReason::kRecovered;
      return std::nullopt;
    }
  }
  const std::string tried =
      recoveries_ > 0 ? " after " + std::to_string(recoveries_) + " recovery behaviour" + (recoveries_ > 1 ? "s" : "") :
                        "";
  return finish(GoalEnd::kAborted, OutcomeResult::failure(failure.code, failure.message + suffix + tried));
}

// ---------------------------------------------------------------------------------------------
// Planning

void NavigationSupervisor::requestReplan(ReplanReason reason)
{
  if (active() && reason != ReplanReason::kNone && pending_ == ReplanReason::kNone)
  {
    pending_ = reason;
  }
}

std::optional<PlanRequest> NavigationSupervisor::nextPlanRequest(double now)
{
  if (!active())
  {
    return std::nullopt;
  }
  ReplanReason reason = pending_;
  if (reason == ReplanReason::kNone && (plan_failing_ || path_.empty()))
  {
    reason = ReplanReason::kPlanFailing;
  }
  if (reason == ReplanReason::kNone && config_.planner_frequency > 0.0 &&
      now - last_plan_attempt_ >= 1.0 / config_.planner_frequency - 1e-9)
  {
    reason = ReplanReason::kPeriodic;
  }
  if (reason == ReplanReason::kNone)
  {
    return std::nullopt;
  }
  pending_ = ReplanReason::kNone;
  return PlanRequest{id_, goal_, reason};
}

std::optional<GoalEnding> NavigationSupervisor::onPlanResult(std::uint64_t id, double now, const OutcomeResult& result,
                                                             const std::vector<NavPose2D>& path,
                                                             const GridGeometry* grid)
{
  if (!isActive(id))
  {
    return std::nullopt;  // the goal ended or changed while planning
  }
  last_plan_attempt_ = now;
  if (result.ok() && !path.empty())
  {
    plan_failing_ = false;
    last_plan_ok_ = now;
    path_ = path;
    ++path_version_;
    state_ = NavState::kControlling;
    near_path_.clear();
    if (grid)
    {
      markNearPath(*grid);
    }
    return std::nullopt;
  }
  plan_failing_ = true;
  const OutcomeResult failure =
      result.ok() ? OutcomeResult::failure(Outcome::kEmptyPath, "the planner returned no poses") : result;
  if (now - last_plan_ok_ >= config_.planner_patience)
  {
    return expire(now, failure, patienceSuffix(config_.planner_patience, "planner_patience"));
  }
  return std::nullopt;
}

bool NavigationSupervisor::onCostmapUpdate(const GridGeometry& grid, const std::vector<int>& changed)
{
  if (!active() || changed.empty())
  {
    return false;
  }
  bool replan = path_.empty() || near_path_.empty() || grid != near_grid_;
  for (std::size_t i = 0; !replan && i < changed.size(); ++i)
  {
    const int c = changed[i];
    replan = c >= 0 && static_cast<std::size_t>(c) < near_path_.size() && near_path_[static_cast<std::size_t>(c)];
  }
  if (replan)
  {
    requestReplan(ReplanReason::kMapChanged);
  }
  return replan;
}

void NavigationSupervisor::markNearPath(const GridGeometry& grid)
{
  near_grid_ = grid;
  if (!grid.validate().empty())
  {
    return;
  }
  near_path_.assign(grid.size(), 0);
  const int r = static_cast<int>(std::ceil(config_.replan_distance / grid.resolution()));
  int last_x = -1000000;
  int last_y = -1000000;
  for (const NavPose2D& p : path_)
  {
    int cx = 0;
    int cy = 0;
    if (!grid.worldToCell(p.x, p.y, cx, cy) || (cx == last_x && cy == last_y))
    {
      continue;
    }
    last_x = cx;
    last_y = cy;
    for (int dy = -r; dy <= r; ++dy)
    {
      for (int dx = -r; dx <= r; ++dx)
      {
        if (dx * dx + dy * dy <= r * r && grid.isInside(cx + dx, cy + dy))
        {
          near_path_[grid.index(cx + dx, cy + dy)] = 1;
        }
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Control

bool NavigationSupervisor::goalReached(const NavPose2D& pose) const
{
  const double dist = std::hypot(goal_.x - pose.x, goal_.y - pose.y);
  const double dyaw = std::fabs(angleDiff(pose.yaw, goal_.yaw));
  return dist <= config_.xy_goal_tolerance && (!config_.use_goal_yaw || dyaw <= config_.yaw_goal_tolerance);
}

ControlDecision NavigationSupervisor::controlStep(std::uint64_t id, double now, const NavPose2D* pose,
                                                  bool controller_has_plan, const std::string& pose_error)
{
  if (!isActive(id))
  {
    return ControlDecision{ControlAction::kIdle, std::nullopt};
  }
  if (!pose)
  {
    if (now - last_control_ok_ > config_.controller_patience)
    {
      return ControlDecision{ControlAction::kGoalEnded,
                             finish(GoalEnd::kAborted, OutcomeResult::failure(Outcome::kControlTfError, pose_error))};
    }
    return ControlDecision{ControlAction::kStop, std::nullopt};
  }
  if (goalReached(*pose))
  {
    char buf[128];
    const double dist = std::hypot(goal_.x - pose->x, goal_.y - pose->y);
    std::snprintf(buf, sizeof(buf), "goal reached, %.3f m from the goal", dist);
    return ControlDecision{ControlAction::kGoalEnded, finish(GoalEnd::kSucceeded, OutcomeResult::success(buf))};
  }
  if (!controller_has_plan)
  {
    // Waiting for the first plan: the planner's patience decides about aborting.
    last_control_ok_ = now;
    progress_set_ = false;
    return ControlDecision{ControlAction::kStop, std::nullopt};
  }
  std::optional<GoalEnding> stuck = checkProgress(now, *pose);
  if (stuck)
  {
    return ControlDecision{ControlAction::kGoalEnded, stuck};
  }
  return ControlDecision{ControlAction::kCompute, std::nullopt};
}

std::optional<GoalEnding> NavigationSupervisor::checkProgress(double now, const NavPose2D& pose)
{
  if (config_.progress_timeout <= 0.0)
  {
    return std::nullopt;
  }
  if (!progress_set_ || std::hypot(pose.x - progress_pose_.x, pose.y - progress_pose_.y) >= config_.progress_distance)
  {
    progress_set_ = true;
    progress_pose_ = pose;
    last_progress_ = now;
    return std::nullopt;
  }
  if (now - last_progress_ <= config_.progress_timeout)
  {
    return std::nullopt;
  }
  char buf[160];
  std::snprintf(buf, sizeof(buf), "no progress: the robot moved less than %.2f m in %.1f s (progress_timeout)",
                config_.progress_distance, config_.progress_timeout);
  progress_set_ = false;
  return expire(now, OutcomeResult::failure(Outcome::kRobotStuck, buf), "");
}

std::optional<GoalEnding> NavigationSupervisor::onControlResult(std::uint64_t id, double now,
                                                                const OutcomeResult& result)
{
  if (!isActive(id))
  {
    return std::nullopt;
  }
  if (result.ok())
  {
    last_control_ok_ = now;
    return std::nullopt;
  }
  requestReplan(ReplanReason::kPathBlocked);  // a fresh plan may get the controller going again
  if (now - last_control_ok_ > config_.controller_patience)
  {
    return expire(now, result, patienceSuffix(config_.controller_patience, "controller_patience"));
  }
  return std::nullopt;
}

}  // namespace e2map
