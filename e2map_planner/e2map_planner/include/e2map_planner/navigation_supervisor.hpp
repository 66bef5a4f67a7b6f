#pragma once
// The ROS-free decision core of the e2map_navigation node (the role of move_base's state
// machine): one goal at a time, planner and controller patience, the abort policy, when to
// replan (new goal, a cost change near the path -- e.g. an emotion update after an event,
// Kim et al. 2024 --, periodic, path blocked, plan failing), the goal-reached test and a
// recovery hook. The ROS shell (Navigation) converts messages, owns threads, timers and the
// action server, feeds the supervisor its inputs (time, pose, plan and control results)
// and carries out the decisions it returns.
//
// Not thread-safe: the shell calls it under one mutex. Times are seconds on any monotonic
// clock the shell chooses (ROS time, possibly simulated).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "e2map_core/grid_geometry.hpp"
#include "e2map_core/result.hpp"
#include "e2map_planner/outcome.hpp"

namespace e2map
{

/// A planar pose: position x, y [m] and heading yaw [rad].
struct NavPose2D
{
  double x{0.0};
  double y{0.0};
  double yaw{0.0};
};

/// Supervisor parameters (the e2map_navigation node's parameters of the same names).
struct NavigationSupervisorConfig
{
  double planner_frequency{0.0};    ///< Hz, periodic replanning; 0 = only on goal, cost change or failure
  double planner_patience{5.0};     ///< s, planning may fail this long before the goal is aborted
  double controller_patience{3.0};  ///< s, the controller may fail this long before the goal is aborted
  double xy_goal_tolerance{0.3};    ///< m, goal reached when the robot is this close (the paper's 0.3 m)
  double yaw_goal_tolerance{0.3};   ///< rad, heading tolerance when use_goal_yaw
  bool use_goal_yaw{false};         ///< also require the goal heading
  double replan_distance{0.5};      ///< m, cost changes this close to the remaining path trigger a replan
  int max_recoveries{0};            ///< recovery hook calls per goal before a patience expiry aborts
  double progress_timeout{0.0};     ///< s, stuck when the robot moved less than progress_distance this long (0 = off)
  double progress_distance{0.1};    ///< m, the movement that counts as progress

  /// Empty when valid, else the reason naming the parameter.
  std::string validate() const;
};

/// Where the current (or last) goal stands.
enum class NavState
{
  kIdle = 0,     ///< no goal has been given yet
  kPlanning,     ///< a goal is active, no plan has been produced for it yet
  kControlling,  ///< a goal is active and has a plan the controller follows
  kSucceeded,    ///< the last goal was reached
  kAborted,      ///< the last goal failed (see lastResult())
  kPreempted     ///< the last goal was canceled or replaced by a new one
};

/// snake_case name of a NavState ("idle", "planning", ...).
std::string toString(NavState state);

/// How a goal ended (the action state the shell reports).
enum class GoalEnd
{
  kSucceeded = 0,
  kAborted,
  kPreempted
};

/// A goal that just ended: the shell stops the robot and reports `end` with `result`.
struct GoalEnding
{
  std::uint64_t id{0};             ///< the goal's id (from setGoal())
  GoalEnd end{GoalEnd::kAborted};  ///< action state to report
  OutcomeResult result;            ///< outcome code plus message
  /// The action status text: "<MBF_NAME>: message" ("INVALID_GOAL: goal cell ... blocked").
  std::string statusText() const;
};

/// Why a plan is due.
enum class ReplanReason
{
  kNone = 0,
  kNewGoal,      ///< a goal was just accepted
  kMapChanged,   ///< the grid geometry changed or costs changed near the path (new map, emotion update)
  kPeriodic,     ///< planner_frequency > 0 and its period elapsed
  kPathBlocked,  ///< the controller failed on the current path
  kPlanFailing,  ///< the last attempt failed (retry until planner_patience)
  kRecovered     ///< a recovery behaviour ran
};

/// snake_case name of a ReplanReason ("new_goal", ...).
std::string toString(ReplanReason reason);

/// A plan the shell should compute now.
struct PlanRequest
{
  std::uint64_t id{0};  ///< goal id the result must be reported with
  NavPose2D goal;       ///< goal in the global frame
  ReplanReason reason{ReplanReason::kNone};
};

/// What the shell should do in this control cycle.
enum class ControlAction
{
  kIdle = 0,  ///< no active goal: keep the robot stopped
  kStop,      ///< stop the robot this cycle (no pose or no plan yet); the goal continues
  kCompute,   ///< ask the controller for a command
  kGoalEnded  ///< the goal ended (see ControlDecision::ending)
};

/// Decision of one control step.
struct ControlDecision
{
  ControlAction action{ControlAction::kIdle};
  std::optional<GoalEnding> ending;  ///< set with kGoalEnded
};

/// What a recovery hook is told.
struct RecoveryRequest
{
  std::uint64_t id{0};    ///< goal id
  OutcomeResult failure;  ///< the failure whose patience expired
  int attempt{1};         ///< 1 for the first recovery of this goal
};

/// Runs a recovery behaviour (clear the costmap, rotate, back up ...) synchronously and
/// returns true when the goal should go on (patience restarts, a replan is requested).
using RecoveryHook = std::function<bool(const RecoveryRequest&)>;

/// One-goal-at-a-time navigation state machine (see the file comment).
class NavigationSupervisor
{
public:
  /// A supervisor with validated parameters (invalid ones are the caller's bug: check
  /// config.validate() first; the constructor does not throw).
  explicit NavigationSupervisor(const NavigationSupervisorConfig& config = NavigationSupervisorConfig());

  /// The parameters.
  const NavigationSupervisorConfig& config() const { return config_; }
  /// Installs the recovery hook (empty = none: a patience expiry aborts at once).
  void setRecoveryHook(RecoveryHook hook) { recovery_ = std::move(hook); }

  // --- goals -----------------------------------------------------------------------------
  /// Accepts a new goal at time `now` (s). A still active goal ends preempted ("preempted by
  /// a new goal"), returned in `preempted`. Returns the new goal's id; a plan is due at once.
  std::uint64_t setGoal(const NavPose2D& goal, double now, std::optional<GoalEnding>* preempted = nullptr);
  /// Ends the active goal as preempted with kControlCanceled and `message`; nothing when idle.
  std::optional<GoalEnding> cancel(const std::string& message = "canceled by the client");
  /// Ends the active goal as aborted with `failure` (the shell's own errors, e.g. shutdown).
  std::optional<GoalEnding> abort(const OutcomeResult& failure);
  /// True while a goal is being pursued.
  bool active() const { return state_ == NavState::kPlanning || state_ == NavState::kControlling; }
  /// True while goal `id` is the active one.
  bool isActive(std::uint64_t id) const { return active() && id == id_; }
  /// Id of the current (or last) goal, 0 before the first.
  std::uint64_t goalId() const { return id_; }
  /// The current (or last) goal.
  const NavPose2D& goal() const { return goal_; }
  /// The state machine's state.
  NavState state() const { return state_; }
  /// Outcome of the last goal that ended (kOk before any).
  const OutcomeResult& lastResult() const { return last_result_; }

  // --- planning --------------------------------------------------------------------------
  /// Asks for a plan (e.g. the shell's own reasons); ignored without an active goal.
  void requestReplan(ReplanReason reason);
  /// Called by the planner thread whenever it wakes: the plan to compute now, if any
  /// (pending request, failing last attempt, or planner_frequency's period elapsed).
  std::optional<PlanRequest> nextPlanRequest(double now);
  /// Reports the result of a PlanRequest. On success `path` becomes the current path and
  /// `grid` (if given) the geometry of its near-path mask. On failure the goal aborts with
  /// the planner's code once it has failed for planner_patience (after recovery attempts).
  /// Results for a goal that is no longer active are ignored.
  std::optional<GoalEnding> onPlanResult(std::uint64_t id, double now, const OutcomeResult& result,
                                         const std::vector<NavPose2D>& path, const GridGeometry* grid);
  /// Reports a costmap update: its geometry and the linear indices of the changed cells.
  /// Requests (and returns true for) a replan when a goal is active and there is no path yet,
  /// the geometry changed, or a changed cell lies within replan_distance of the path.
  bool onCostmapUpdate(const GridGeometry& grid, const std::vector<int>& changed);
  /// The current path (empty before the first plan of the goal).
  const std::vector<NavPose2D>& path() const { return path_; }
  /// Increments whenever path() changes (a new plan, a new goal, a goal end).
  std::uint64_t pathVersion() const { return path_version_; }

  // --- control ---------------------------------------------------------------------------
  /// Goal-reached test: within xy_goal_tolerance and (with use_goal_yaw) yaw_goal_tolerance.
  bool goalReached(const NavPose2D& pose) const;
  /// First step of a control cycle of goal `id`: with the robot pose (nullptr with
  /// `pose_error` when unavailable) and whether the controller holds a plan, decides whether
  /// the goal is reached (kGoalEnded, kOk), must wait (kStop), or the controller runs (kCompute).
  /// A pose missing longer than controller_patience aborts with kControlTfError.
  ControlDecision controlStep(std::uint64_t id, double now, const NavPose2D* pose, bool controller_has_plan,
                              const std::string& pose_error = "");
  /// Second step: the controller's result (or the refusal of a plan, kInvalidPath). On
  /// failure a replan is requested (path blocked) and the goal aborts once the controller has
  /// failed for controller_patience (after recovery attempts).
  std::optional<GoalEnding> onControlResult(std::uint64_t id, double now, const OutcomeResult& result);

private:
  /// Ends the active goal, records the result, clears the path.
  GoalEnding finish(GoalEnd end, const OutcomeResult& result);
  /// A failure whose patience expired: runs the recovery hook if allowed (returns nothing
  /// and restarts the clocks when it succeeded), else aborts with `failure` + `suffix`.
  std::optional<GoalEnding> expire(double now, const OutcomeResult& failure, const std::string& suffix);
  /// Marks the cells within replan_distance of the path on `grid`.
  void markNearPath(const GridGeometry& grid);

  NavigationSupervisorConfig config_;
  RecoveryHook recovery_;
  NavState state_{NavState::kIdle};
  std::uint64_t id_{0};
  NavPose2D goal_;
  OutcomeResult last_result_;
  // Planning.
  ReplanReason pending_{ReplanReason::kNone};
  bool plan_failing_{false};
  double last_plan_ok_{0.0};       ///< s, last successful plan (or goal start)
  double last_plan_attempt_{0.0};  ///< s, last reported plan result (or goal start)
  std::vector<NavPose2D> path_;
  std::uint64_t path_version_{0};
  GridGeometry near_grid_;
  std::vector<std::uint8_t> near_path_;  ///< cells within replan_distance of the path
  // Control.
  double last_control_ok_{0.0};  ///< s, last valid command (or goal start / waiting for a plan)
  int recoveries_{0};
  // Stuck detection.
  bool progress_set_{false};
  NavPose2D progress_pose_;    ///< where the robot was when it last made progress
  double last_progress_{0.0};  ///< s, when it last made progress
  /// kRobotStuck (through expire()) when the robot made no progress for progress_timeout.
  std::optional<GoalEnding> checkProgress(double now, const NavPose2D& pose);
};

}  // namespace e2map
