// Unit tests of the ROS-free NavigationSupervisor: every state transition, patience expiry,
// abort reasons, replan triggers, goal reached / not reached, preemption and cancel.
// Each test builds its own supervisor (no shared state, any order).
#include <gtest/gtest.h>

#include <vector>

#include "e2map_planner/navigation_supervisor.hpp"

namespace
{
using e2map::ControlAction;
using e2map::GoalEnd;
using e2map::GridGeometry;
using e2map::NavigationSupervisor;
using e2map::NavigationSupervisorConfig;
using e2map::NavPose2D;
using e2map::NavState;
using e2map::Outcome;
using e2map::OutcomeResult;
using e2map::ReplanReason;

const NavPose2D kGoal{5.0, 2.0, 0.0};
const NavPose2D kFar{1.0, 2.0, 0.0};

/// A straight path from (1, 2) to (5, 2) in 0.1 m steps.
std::vector<NavPose2D> straightPath()
{
  std::vector<NavPose2D> path;
  for (int i = 0; i <= 40; ++i)
  {
    path.push_back({1.0 + 0.1 * i, 2.0, 0.0});
  }
  return path;
}

/// A 200 x 100 grid of 0.05 m at the origin (10 m x 5 m).
GridGeometry grid()
{
  return GridGeometry(0.05, 0.0, 0.0, 200, 100);
}

int cellAt(double x, double y)
{
  return static_cast<int>(y / 0.05) * 200 + static_cast<int>(x / 0.05);
}

/// A supervisor with a goal at t = 0 whose first plan succeeded at t = 0.1.
NavigationSupervisor planned(const NavigationSupervisorConfig& config = NavigationSupervisorConfig())
{
  NavigationSupervisor s(config);
  const std::uint64_t id = s.setGoal(kGoal, 0.0);
  const auto request = s.nextPlanRequest(0.0);
  const GridGeometry g = grid();
  s.onPlanResult(id, 0.1, OutcomeResult::success(), straightPath(), &g);
  (void)request;
  return s;
}

TEST(NavigationSupervisor, StartsIdleWithoutPlanRequests)
{
  NavigationSupervisor s;
  EXPECT_EQ(s.state(), NavState::kIdle);
  EXPECT_FALSE(s.active());
  EXPECT_FALSE(s.nextPlanRequest(10.0).has_value());
  EXPECT_EQ(s.controlStep(0, 0.0, &kFar, true).action, ControlAction::kIdle);
  EXPECT_FALSE(s.cancel().has_value());
}

TEST(NavigationSupervisor, NewGoalGoesToPlanningAndAsksForAPlan)
{
  NavigationSupervisor s;
  const std::uint64_t id = s.setGoal(kGoal, 1.0);
  EXPECT_EQ(id, 1u);
  EXPECT_EQ(s.state(), NavState::kPlanning);
  const auto request = s.nextPlanRequest(1.0);
  ASSERT_TRUE(request.has_value());
  EXPECT_EQ(request->id, id);
  EXPECT_EQ(request->reason, ReplanReason::kNewGoal);
  EXPECT_DOUBLE_EQ(request->goal.x, 5.0);
}

TEST(NavigationSupervisor, SuccessfulPlanGoesToControlling)
{
  NavigationSupervisor s = planned();
  EXPECT_EQ(s.state(), NavState::kControlling);
  EXPECT_EQ(s.path().size(), 41u);
  // No request pending, no periodic replanning: the planner stays idle.
  EXPECT_FALSE(s.nextPlanRequest(0.5).has_value());
  EXPECT_EQ(s.controlStep(1, 0.2, &kFar, true).action, ControlAction::kCompute);
}

TEST(NavigationSupervisor, WaitsForThePlanWithoutSpendingControllerPatience)
{
  NavigationSupervisor s;
  const std::uint64_t id = s.setGoal(kGoal, 0.0);
  // Far beyond controller_patience (3 s) without a plan: only stop, never abort.
  EXPECT_EQ(s.controlStep(id, 4.0, &kFar, false).action, ControlAction::kStop);
  EXPECT_TRUE(s.active());
  EXPECT_EQ(s.controlStep(id, 4.5, &kFar, true).action, ControlAction::kCompute);
}

TEST(NavigationSupervisor, GoalReachedWithinXyTolerance)
{
  NavigationSupervisor s = planned();
  const NavPose2D near{4.75, 2.1, 3.0};  // 0.27 m away, heading ignored by default
  const auto d = s.controlStep(1, 1.0, &near, true);
  ASSERT_EQ(d.action, ControlAction::kGoalEnded);
  ASSERT_TRUE(d.ending.has_value());
  EXPECT_EQ(d.ending->end, GoalEnd::kSucceeded);
  EXPECT_TRUE(d.ending->result.ok());
  EXPECT_EQ(d.ending->statusText(), "SUCCESS: goal reached, 0.269 m from the goal");
  EXPECT_EQ(s.state(), NavState::kSucceeded);
  EXPECT_TRUE(s.path().empty());
}

TEST(NavigationSupervisor, GoalNotReachedJustOutsideTolerance)
{
  NavigationSupervisor s = planned();
  const NavPose2D outside{4.69, 2.0, 0.0};  // 0.31 m
  EXPECT_FALSE(s.goalReached(outside));
  EXPECT_EQ(s.controlStep(1, 1.0, &outside, true).action, ControlAction::kCompute);
}

TEST(NavigationSupervisor, GoalYawToleranceWhenRequired)
{
  NavigationSupervisorConfig c;
  c.use_goal_yaw = true;
  c.yaw_goal_tolerance = 0.2;
  NavigationSupervisor s = planned(c);
  EXPECT_FALSE(s.goalReached({5.0, 2.0, 0.25}));
  EXPECT_TRUE(s.goalReached({5.0, 2.0, -0.15}));
  EXPECT_TRUE(s.goalReached({5.0, 2.0, 2.0 * 3.14159265358979 + 0.1}));  // wraps around
}

TEST(NavigationSupervisor, CancelEndsTheGoalPreempted)
{
  NavigationSupervisor s = planned();
  const auto ending = s.cancel();
  ASSERT_TRUE(ending.has_value());
  EXPECT_EQ(ending->end, GoalEnd::kPreempted);
  EXPECT_EQ(ending->result.code, Outcome::kControlCanceled);
  EXPECT_EQ(ending->statusText(), "CONTROL_CANCELED: canceled by the client");
  EXPECT_EQ(s.state(), NavState::kPreempted);
  EXPECT_FALSE(s.cancel().has_value());  // nothing left to cancel
  EXPECT_FALSE(s.nextPlanRequest(5.0).has_value());
}

TEST(NavigationSupervisor, NewGoalPreemptsTheActiveOne)
{
  NavigationSupervisor s = planned();
  std::optional<e2map::GoalEnding> preempted;
  const std::uint64_t id2 = s.setGoal({8.0, 1.0, 0.0}, 2.0, &preempted);
  ASSERT_TRUE(preempted.has_value());
  EXPECT_EQ(preempted->id, 1u);
  EXPECT_EQ(preempted->end, GoalEnd::kPreempted);
  EXPECT_EQ(preempted->result.message, "preempted by a new goal");
  EXPECT_EQ(id2, 2u);
  EXPECT_EQ(s.state(), NavState::kPlanning);
  EXPECT_TRUE(s.path().empty());
  // A late plan result of the old goal is ignored.
  EXPECT_FALSE(s.onPlanResult(1, 2.1, OutcomeResult::success(), straightPath(), nullptr).has_value());
  EXPECT_EQ(s.state(), NavState::kPlanning);
}

TEST(NavigationSupervisor, NewGoalAfterAnEndedOneIsNotAPreemption)
{
  NavigationSupervisor s = planned();
  s.cancel();
  std::optional<e2map::GoalEnding> preempted;
  s.setGoal(kGoal, 3.0, &preempted);
  EXPECT_FALSE(preempted.has_value());
  EXPECT_EQ(s.state(), NavState::kPlanning);
}

TEST(NavigationSupervisor, PlannerPatienceExpiryAbortsWithThePlannerCode)
{
  NavigationSupervisor s;  // planner_patience 5 s
  const std::uint64_t id = s.setGoal(kGoal, 0.0);
  const auto blocked = OutcomeResult::failure(Outcome::kInvalidGoal, "goal cell (1, 2) is blocked");
  for (double t = 0.25; t < 5.0; t += 0.25)
  {
    ASSERT_TRUE(s.nextPlanRequest(t).has_value()) << t;  // failing: retried on every wake-up
    ASSERT_FALSE(s.onPlanResult(id, t, blocked, {}, nullptr).has_value()) << t;
  }
  const auto ending = s.onPlanResult(id, 5.0, blocked, {}, nullptr);
  ASSERT_TRUE(ending.has_value());
  EXPECT_EQ(ending->end, GoalEnd::kAborted);
  EXPECT_EQ(ending->result.code, Outcome::kInvalidGoal);
  EXPECT_EQ(ending->statusText(), "INVALID_GOAL: goal cell (1, 2) is blocked (for 5.000000 s, planner_patience)");
  EXPECT_EQ(s.state(), NavState::kAborted);
  EXPECT_EQ(s.lastResult().code, Outcome::kInvalidGoal);
}

TEST(NavigationSupervisor, ZeroPlannerPatienceAbortsOnTheFirstFailure)
{
  NavigationSupervisorConfig c;
  c.planner_patience = 0.0;
  NavigationSupervisor s(c);
  const std::uint64_t id = s.setGoal(kGoal, 0.0);
  const auto ending = s.onPlanResult(id, 0.0, OutcomeResult::failure(Outcome::kPlanOutOfMap, "outside"), {}, nullptr);
  ASSERT_TRUE(ending.has_value());
  EXPECT_EQ(ending->result.code, Outcome::kPlanOutOfMap);
}

TEST(NavigationSupervisor, EmptySuccessfulPlanCountsAsEmptyPathFailure)
{
  NavigationSupervisorConfig c;
  c.planner_patience = 0.0;
  NavigationSupervisor s(c);
  const std::uint64_t id = s.setGoal(kGoal, 0.0);
  const auto ending = s.onPlanResult(id, 0.0, OutcomeResult::success(), {}, nullptr);
  ASSERT_TRUE(ending.has_value());
  EXPECT_EQ(ending->result.code, Outcome::kEmptyPath);
}

TEST(NavigationSupervisor, PlanFailureWhileControllingKeepsTheOldPath)
{
  NavigationSupervisor s = planned();
  s.requestReplan(ReplanReason::kMapChanged);
  ASSERT_TRUE(s.nextPlanRequest(1.0).has_value());
  EXPECT_FALSE(s.onPlanResult(1, 1.0, OutcomeResult::failure(Outcome::kNoPathFound, "no path"), {}, nullptr));
  EXPECT_EQ(s.state(), NavState::kControlling);
  EXPECT_EQ(s.path().size(), 41u);
  const auto retry = s.nextPlanRequest(1.25);
  ASSERT_TRUE(retry.has_value());
  EXPECT_EQ(retry->reason, ReplanReason::kPlanFailing);
  // A success in time restarts the patience clock.
  EXPECT_FALSE(s.onPlanResult(1, 5.0, OutcomeResult::success(), straightPath(), nullptr));
  EXPECT_FALSE(s.onPlanResult(1, 9.0, OutcomeResult::failure(Outcome::kNoPathFound, "no path"), {}, nullptr));
  EXPECT_TRUE(s.active());
}

TEST(NavigationSupervisor, ControllerPatienceExpiryAbortsWithTheControllerCode)
{
  NavigationSupervisor s = planned();  // controller_patience 3 s
  ASSERT_FALSE(s.onControlResult(1, 1.0, OutcomeResult::success()));
  const auto collision = OutcomeResult::failure(Outcome::kCollision, "every sample collides");
  EXPECT_FALSE(s.onControlResult(1, 2.0, collision));
  EXPECT_FALSE(s.onControlResult(1, 4.0, collision));  // exactly 3 s: not yet
  const auto ending = s.onControlResult(1, 4.1, collision);
  ASSERT_TRUE(ending.has_value());
  EXPECT_EQ(ending->end, GoalEnd::kAborted);
  EXPECT_EQ(ending->statusText(), "COLLISION: every sample collides (for 3.000000 s, controller_patience)");
}

TEST(NavigationSupervisor, ControllerFailureRequestsAReplanForTheBlockedPath)
{
  NavigationSupervisor s = planned();
  EXPECT_FALSE(s.nextPlanRequest(0.5).has_value());
  s.onControlResult(1, 0.6, OutcomeResult::failure(Outcome::kNoValidCmd, "no command"));
  const auto request = s.nextPlanRequest(0.7);
  ASSERT_TRUE(request.has_value());
  EXPECT_EQ(request->reason, ReplanReason::kPathBlocked);
}

TEST(NavigationSupervisor, RefusedPlanAbortsWithInvalidPathAfterPatience)
{
  NavigationSupervisor s = planned();
  const auto refused = OutcomeResult::failure(Outcome::kInvalidPath, "the controller refused the plan");
  EXPECT_FALSE(s.onControlResult(1, 1.0, refused));
  const auto ending = s.onControlResult(1, 3.2, refused);
  ASSERT_TRUE(ending.has_value());
  EXPECT_EQ(ending->result.code, Outcome::kInvalidPath);
}

TEST(NavigationSupervisor, MissingPoseStopsThenAbortsWithTfError)
{
  NavigationSupervisor s = planned();
  EXPECT_EQ(s.controlStep(1, 2.0, nullptr, true, "no tf").action, ControlAction::kStop);
  const auto d = s.controlStep(1, 3.5, nullptr, true, "no tf");
  ASSERT_EQ(d.action, ControlAction::kGoalEnded);
  EXPECT_EQ(d.ending->result.code, Outcome::kControlTfError);
  EXPECT_EQ(d.ending->statusText(), "CONTROL_TF_ERROR: no tf");
}

TEST(NavigationSupervisor, ShellAbortEndsTheGoal)
{
  NavigationSupervisor s = planned();
  const auto ending = s.abort(OutcomeResult::failure(Outcome::kControlCanceled, "the navigation node shuts down"));
  ASSERT_TRUE(ending.has_value());
  EXPECT_EQ(ending->end, GoalEnd::kAborted);
  EXPECT_EQ(s.state(), NavState::kAborted);
  EXPECT_FALSE(s.abort(OutcomeResult::failure(Outcome::kControlFailure, "again")).has_value());
}

TEST(NavigationSupervisor, CostChangeNearThePathTriggersAReplan)
{
  NavigationSupervisor s = planned();  // replan_distance 0.5 m
  EXPECT_TRUE(s.onCostmapUpdate(grid(), {cellAt(3.0, 2.4)}));
  const auto request = s.nextPlanRequest(1.0);
  ASSERT_TRUE(request.has_value());
  EXPECT_EQ(request->reason, ReplanReason::kMapChanged);
}

TEST(NavigationSupervisor, CostChangeFarFromThePathDoesNotReplan)
{
  NavigationSupervisor s = planned();
  EXPECT_FALSE(s.onCostmapUpdate(grid(), {cellAt(3.0, 4.0), cellAt(9.0, 0.5)}));
  EXPECT_FALSE(s.nextPlanRequest(1.0).has_value());
  EXPECT_FALSE(s.onCostmapUpdate(grid(), {}));  // nothing changed
}

TEST(NavigationSupervisor, NewMapGeometryTriggersAReplan)
{
  NavigationSupervisor s = planned();
  const GridGeometry bigger(0.05, 0.0, 0.0, 400, 100);
  EXPECT_TRUE(s.onCostmapUpdate(bigger, {0}));
  EXPECT_EQ(s.nextPlanRequest(1.0)->reason, ReplanReason::kMapChanged);
}

TEST(NavigationSupervisor, CostmapUpdateWithoutAGoalIsIgnored)
{
  NavigationSupervisor s;
  EXPECT_FALSE(s.onCostmapUpdate(grid(), {1, 2, 3}));
}

TEST(NavigationSupervisor, PeriodicReplanningAtPlannerFrequency)
{
  NavigationSupervisorConfig c;
  c.planner_frequency = 2.0;  // every 0.5 s
  NavigationSupervisor s = planned(c);
  EXPECT_FALSE(s.nextPlanRequest(0.4).has_value());
  const auto request = s.nextPlanRequest(0.6);
  ASSERT_TRUE(request.has_value());
  EXPECT_EQ(request->reason, ReplanReason::kPeriodic);
}

TEST(NavigationSupervisor, RecoveryHookRunsBeforeAnAbortAndRestartsPatience)
{
  NavigationSupervisorConfig c;
  c.max_recoveries = 1;
  NavigationSupervisor s(c);
  std::vector<e2map::RecoveryRequest> calls;
  s.setRecoveryHook([&calls](const e2map::RecoveryRequest& r) {
    calls.push_back(r);
    return true;
  });
  const std::uint64_t id = s.setGoal(kGoal, 0.0);
  const auto fail = OutcomeResult::failure(Outcome::kNoPathFound, "no path");
  EXPECT_FALSE(s.onPlanResult(id, 5.0, fail, {}, nullptr).has_value());  // recovered instead
  ASSERT_EQ(calls.size(), 1u);
  EXPECT_EQ(calls[0].attempt, 1);
  EXPECT_EQ(calls[0].failure.code, Outcome::kNoPathFound);
  EXPECT_EQ(s.nextPlanRequest(5.1)->reason, ReplanReason::kRecovered);
  EXPECT_FALSE(s.onPlanResult(id, 9.0, fail, {}, nullptr).has_value());  // patience restarted at 5 s
  const auto ending = s.onPlanResult(id, 10.0, fail, {}, nullptr);       // no recovery left
  ASSERT_TRUE(ending.has_value());
  EXPECT_EQ(ending->result.code, Outcome::kNoPathFound);
  EXPECT_EQ(calls.size(), 1u);
}

TEST(NavigationSupervisor, FailedRecoveryAborts)
{
  NavigationSupervisorConfig c;
  c.max_recoveries = 3;
  NavigationSupervisor s = planned(c);
  int calls = 0;
  s.setRecoveryHook([&calls](const e2map::RecoveryRequest&) {
    ++calls;
    return false;
  });
  const auto ending = s.onControlResult(1, 5.0, OutcomeResult::failure(Outcome::kCollision, "stuck"));
  ASSERT_TRUE(ending.has_value());
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(ending->result.code, Outcome::kCollision);
}

TEST(NavigationSupervisor, NoProgressForProgressTimeoutIsStuck)
{
  NavigationSupervisorConfig c;
  c.progress_timeout = 2.0;
  c.progress_distance = 0.1;
  NavigationSupervisor s = planned(c);
  const NavPose2D start{0.0, 0.0, 0.0}, crept{0.05, 0.0, 0.0}, moved{0.2, 0.0, 0.0};
  EXPECT_EQ(s.controlStep(1, 1.0, &start, true).action, ControlAction::kCompute);
  EXPECT_EQ(s.controlStep(1, 2.5, &crept, true).action, ControlAction::kCompute);  // 1.5 s: not yet
  EXPECT_EQ(s.controlStep(1, 2.9, &moved, true).action, ControlAction::kCompute);  // progress: clock restarts
  EXPECT_EQ(s.controlStep(1, 4.8, &moved, true).action, ControlAction::kCompute);
  const e2map::ControlDecision d = s.controlStep(1, 5.0, &moved, true);
  ASSERT_EQ(d.action, ControlAction::kGoalEnded);
  EXPECT_EQ(d.ending->result.code, Outcome::kRobotStuck);
  EXPECT_EQ(d.ending->statusText().rfind("ROBOT_STUCK: no progress", 0), 0u) << d.ending->statusText();
}

TEST(NavigationSupervisor, StuckRunsTheRecoveriesThenAbortsSayingSo)
{
  NavigationSupervisorConfig c;
  c.progress_timeout = 1.0;
  c.max_recoveries = 2;
  NavigationSupervisor s = planned(c);
  int calls = 0;
  s.setRecoveryHook([&calls](const e2map::RecoveryRequest& r) {
    EXPECT_EQ(r.failure.code, Outcome::kRobotStuck);
    ++calls;
    return true;
  });
  const NavPose2D p{0.0, 0.0, 0.0};
  double t = 1.0;
  std::optional<e2map::GoalEnding> ending;
  for (; t < 20.0 && !ending; t += 0.1)
    ending = s.controlStep(1, t, &p, true).ending;
  ASSERT_TRUE(ending.has_value());
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(ending->result.code, Outcome::kRobotStuck);
  EXPECT_NE(ending->result.message.find("after 2 recovery behaviours"), std::string::npos) << ending->result.message;
}

TEST(NavigationSupervisor, ConfigValidationNamesTheParameter)
{
  NavigationSupervisorConfig c;
  EXPECT_EQ(c.validate(), "");
  c.xy_goal_tolerance = 0.0;
  EXPECT_NE(c.validate().find("xy_goal_tolerance"), std::string::npos);
  c = NavigationSupervisorConfig();
  c.planner_patience = -1.0;
  EXPECT_NE(c.validate().find("planner_patience"), std::string::npos);
  c = NavigationSupervisorConfig();
  c.max_recoveries = -1;
  EXPECT_NE(c.validate().find("max_recoveries"), std::string::npos);
  c = NavigationSupervisorConfig();
  c.progress_distance = 0.0;
  EXPECT_NE(c.validate().find("progress_distance"), std::string::npos);
}

TEST(Outcome, NamesKeepTheMbfNumbersAndUpperCaseNames)
{
  EXPECT_EQ(e2map::toNumber(Outcome::kOk), 0u);
  EXPECT_EQ(e2map::toNumber(Outcome::kNoPathFound), 54u);
  EXPECT_EQ(e2map::toNumber(Outcome::kControlOutOfMap), 115u);
  EXPECT_EQ(e2map::mbfName(Outcome::kOk), "SUCCESS");
  EXPECT_EQ(e2map::mbfName(Outcome::kPlanOutOfMap), "PLAN_OUT_OF_MAP");
  EXPECT_EQ(e2map::toString(Outcome::kPlanOutOfMap), "plan_out_of_map");
  EXPECT_EQ(e2map::toString(Outcome::kOk), "ok");
  EXPECT_EQ(e2map::mbfName(static_cast<Outcome>(77)), "UNKNOWN_77");
  EXPECT_TRUE(e2map::isPlannerFailure(Outcome::kInvalidGoal));
  EXPECT_FALSE(e2map::isPlannerFailure(Outcome::kCollision));
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
