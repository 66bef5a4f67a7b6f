// MPPI controller (Williams et al. 2017) in closed loop with its own kinematic model, fixed
// seeds: convergence, obstacle and cost avoidance (limits, warm start and input checks are in
// test_mppi_controller_limits.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "e2map_planner/mppi/controller.hpp"
#include "e2map_planner/mppi/critic_factory.hpp"
#include "test_mppi_helpers.hpp"

using namespace e2map::mppi;
using namespace e2map::mppi::test;
namespace costmap = e2map::costmap;

TEST(MppiController, DiffDriveReachesGoalPoseOnEmptyMap)
{
  MppiController controller(testConfig());
  const auto path = straightPath(0.0, 2.0, M_PI / 2.0);
  ASSERT_TRUE(controller.setPath(path).ok());
  const SimRun run = simulate(controller, RobotState{}, path.back(), 240);
  ASSERT_TRUE(run.all_ok);
  // 2 m at <= 0.5 m/s takes >= 80 cycles of 0.05 s; allow twice that.
  ASSERT_GT(run.steps_to_goal, 80);
  EXPECT_LT(run.steps_to_goal, 160);
  const Pose2D end = run.states.back().pose;
  EXPECT_LT(std::hypot(end.x - 2.0, end.y), 0.1);
  EXPECT_LT(headingError(end.theta, M_PI / 2.0), 0.1);
  EXPECT_LT(std::abs(run.cmds.back().vx), 0.05);  // settled
}

TEST(MppiController, DiffDriveTurnsAroundForAGoalBehind)
{
  MppiController controller(testConfig());
  const auto path = straightPath(0.0, -1.5, M_PI);
  ASSERT_TRUE(controller.setPath(path).ok());
  const SimRun run = simulate(controller, RobotState{}, path.back(), 300);
  ASSERT_TRUE(run.all_ok);
  EXPECT_GT(run.steps_to_goal, 0);
  EXPECT_LT(run.steps_to_goal, 200);
  // Reversing is penalised: most of the way is driven forwards after turning.
  double reverse = 0.0, forward = 0.0;
  for (const Twist2D& c : run.cmds)
    (c.vx < 0.0 ? reverse : forward) += std::abs(c.vx) * 0.05;
  EXPECT_GT(forward, 2.0 * reverse);
}

TEST(MppiController, FollowsAnLShapedPath)
{
  // (0,0) -> (2,0) -> (2,2) at 0.05 m spacing, as a grid planner returns it.
  std::vector<Pose2D> path;
  for (int i = 0; i <= 40; ++i)
    path.push_back(Pose2D{0.05 * i, 0.0, 0.0});
  for (int i = 1; i <= 40; ++i)
    path.push_back(Pose2D{2.0, 0.05 * i, M_PI / 2.0});
  const auto deviation = [&path](const SimRun& run) {
    double worst = 0.0;
    for (const RobotState& s : run.states)
    {
      double d = 1e9;
      for (const Pose2D& p : path)
        d = std::min(d, std::hypot(p.x - s.pose.x, p.y - s.pose.y));
      worst = std::max(worst, d);
    }
    return worst;
  };
  MppiController controller(testConfig());
  controller.setPath(path);
  const SimRun run = simulate(controller, RobotState{}, path.back(), 300);
  ASSERT_TRUE(run.all_ok);
  EXPECT_GT(run.steps_to_goal, 0);
  EXPECT_LT(deviation(run), 0.4);  // the 2.8 s horizon rounds the corner
  MppiConfig authors = MppiConfig::authorsPreset();
  authors.seed = 42;
  MppiController short_horizon(authors);
  short_horizon.setPath(path);
  const SimRun run2 = simulate(short_horizon, RobotState{}, path.back(), 200);
  ASSERT_TRUE(run2.all_ok);
  EXPECT_GT(run2.steps_to_goal, 0);
  EXPECT_LT(deviation(run2), 0.25);
}

TEST(MppiController, FullPathSetAgainEveryCycleStillProgresses)
{
  // A wrapper may hand over the whole global plan (starting behind the robot) every cycle.
  MppiConfig config = MppiConfig::authorsPreset();
  config.seed = 42;
  MppiController controller(config);
  const auto path = straightPath(-1.0, 4.0, 0.0);
  RobotState state;
  const double dt = 1.0 / config.controller_frequency;
  int reached = -1;
  for (int k = 0; k < 250 && reached < 0; ++k)
  {
    ASSERT_TRUE(controller.setPath(path).ok());
    const MppiResult r = controller.computeVelocity(state);
    ASSERT_TRUE(r.ok()) << r.message;
    state.pose.x += r.cmd.vx * std::cos(state.pose.theta) * dt;
    state.pose.y += r.cmd.vx * std::sin(state.pose.theta) * dt;
    state.pose.theta += r.cmd.wz * dt;
    state.velocity = r.cmd;
    if (std::hypot(state.pose.x - 4.0, state.pose.y) < 0.1)
      reached = k;
  }
  EXPECT_GT(reached, 80);  // 4 m at <= 0.5 m/s
}

TEST(MppiController, OmniReachesSinglePoseGoal)
{
  MppiConfig config = testConfig();
  config.motion_model = "omni";
  MppiController controller(config);
  const Pose2D goal{1.0, 1.0, 0.0};
  ASSERT_TRUE(controller.setPath({goal}).ok());
  const SimRun run = simulate(controller, RobotState{}, goal, 200);
  ASSERT_TRUE(run.all_ok);
  EXPECT_GT(run.steps_to_goal, 0);
  EXPECT_LT(run.steps_to_goal, 120);
  const Pose2D end = run.states.back().pose;
  EXPECT_LT(std::hypot(end.x - 1.0, end.y - 1.0), 0.05);
  EXPECT_LT(headingError(end.theta, 0.0), 0.1);
  bool used_vy = false;
  for (const Twist2D& c : run.cmds)
    used_vy = used_vy || std::abs(c.vy) > 0.1;
  EXPECT_TRUE(used_vy);
}

TEST(MppiController, AuthorsPresetReachesGoal)
{
  MppiConfig config = MppiConfig::authorsPreset();
  config.seed = 42;
  MppiController controller(config);
  const auto path = straightPath(0.0, 2.0, 0.0);
  ASSERT_TRUE(controller.setPath(path).ok());
  const SimRun run = simulate(controller, RobotState{}, path.back(), 150);  // 15 s at 10 Hz
  ASSERT_TRUE(run.all_ok);
  EXPECT_GT(run.steps_to_goal, 40);  // >= 4 s for 2 m at 0.5 m/s
  EXPECT_LT(run.steps_to_goal, 120);
}

TEST(MppiController, AuthorsPresetAvoidsObstacleAndTurnsAround)
{
  MppiConfig config = MppiConfig::authorsPreset();
  config.seed = 42;
  {
    MppiController controller(config);
    const auto path = straightPath(0.0, 4.0, 0.0);
    const auto grid = obstacleGrid(2.0, 0.3);
    controller.setPath(path);
    controller.setCostmap(grid);
    const SimRun run = simulate(controller, RobotState{}, path.back(), 300);
    ASSERT_TRUE(run.all_ok);
    EXPECT_GT(run.steps_to_goal, 0);
    int worst = 0;
    for (const RobotState& s : run.states)
      worst = std::max(worst, static_cast<int>(grid->costAt(s.pose.x, s.pose.y)));
    EXPECT_LT(worst, static_cast<int>(costmap::kInscribedInflatedObstacle));
  }
  {
    MppiController controller(config);
    const auto path = straightPath(0.0, -1.5, M_PI);
    controller.setPath(path);
    // A diff-drive base may end a few cm beside the goal after turning: 0.15 m tolerance
    // (the paper counts goals within 0.3 m as reached).
    const SimRun run = simulate(controller, RobotState{}, path.back(), 300, 0.15);
    ASSERT_TRUE(run.all_ok);
    EXPECT_GT(run.steps_to_goal, 0);
    EXPECT_LT(headingError(run.states.back().pose.theta, M_PI), 0.1);
  }
}

TEST(MppiController, SeveralIterationsWithFewSamplesReachGoal)
{
  MppiConfig config = testConfig();
  config.batch_size = 300;
  config.iteration_count = 3;
  MppiController controller(config);
  const auto path = straightPath(0.0, 2.0, 0.0);
  controller.setPath(path);
  const SimRun run = simulate(controller, RobotState{}, path.back(), 200);
  ASSERT_TRUE(run.all_ok);
  EXPECT_GT(run.steps_to_goal, 80);
  EXPECT_LT(run.steps_to_goal, 160);
}

TEST(MppiController, AvoidsObstacleThePathClips)
{
  const auto path = straightPath(0.0, 4.0, 0.0);
  const auto grid = obstacleGrid(2.0, 0.3);  // the path crosses the inscribed ring
  // Without the cost map critic the robot follows the path into the inscribed ring.
  {
    MppiController blind(testConfig());
    auto critics = defaultCritics();
    critics.erase(critics.begin() + 1);  // CostMapCritic
    blind.setCritics(critics);
    blind.setPath(path);
    blind.setCostmap(grid);
    const SimRun run = simulate(blind, RobotState{}, path.back(), 300);
    int worst = 0;
    for (const RobotState& s : run.states)
      worst = std::max(worst, static_cast<int>(grid->costAt(s.pose.x, s.pose.y)));
    EXPECT_GE(worst, static_cast<int>(costmap::kInscribedInflatedObstacle));
  }
  MppiController controller(testConfig());
  ASSERT_TRUE(controller.setPath(path).ok());
  ASSERT_TRUE(controller.setCostmap(grid).ok());
  const SimRun run = simulate(controller, RobotState{}, path.back(), 500);
  ASSERT_TRUE(run.all_ok);
  EXPECT_GT(run.steps_to_goal, 0);
  int worst = 0;
  double min_clearance = 1e9;
  for (const RobotState& s : run.states)
  {
    worst = std::max(worst, static_cast<int>(grid->costAt(s.pose.x, s.pose.y)));
    min_clearance = std::min(min_clearance, std::hypot(s.pose.x - 2.0, s.pose.y - 0.3));
  }
  EXPECT_LT(worst, static_cast<int>(costmap::kInscribedInflatedObstacle));
  EXPECT_GT(min_clearance, 0.4);
}

TEST(MppiController, KeepsClearOfCostBlobBesideThePath)
{
  const auto path = straightPath(0.0, 4.0, 0.0);
  const auto grid = blobGrid(2.0, 0.3);
  const auto execute = [&](bool with_cost_critic) {
    MppiController controller(testConfig());
    if (!with_cost_critic)
    {
      auto critics = defaultCritics();
      critics.erase(critics.begin() + 1);  // CostMapCritic
      controller.setCritics(critics);
    }
    controller.setPath(path);
    controller.setCostmap(grid);
    return simulate(controller, RobotState{}, path.back(), 300);
  };
  const auto stats = [&](const SimRun& run, int* worst, double* clearance) {
    *worst = 0;
    *clearance = 1e9;
    for (const RobotState& s : run.states)
    {
      *worst = std::max(*worst, static_cast<int>(grid->costAt(s.pose.x, s.pose.y)));
      *clearance = std::min(*clearance, std::hypot(s.pose.x - 2.0, s.pose.y - 0.3));
    }
  };
  const SimRun with = execute(true);
  const SimRun without = execute(false);
  ASSERT_TRUE(with.all_ok && without.all_ok);
  EXPECT_GT(with.steps_to_goal, 0);
  EXPECT_GT(without.steps_to_goal, 0);
  int worst_with, worst_without;
  double clear_with, clear_without;
  stats(with, &worst_with, &clear_with);
  stats(without, &worst_without, &clear_without);
  EXPECT_LT(worst_with, worst_without - 15);
  EXPECT_GT(clear_with, clear_without + 0.03);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
