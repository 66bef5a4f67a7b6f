// MPPI controller (Williams et al. 2017) in closed loop with its own kinematic model, fixed
// seeds: convergence, obstacle and cost avoidance, limits, warm start, refusal of bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "e2map_planner/mppi/controller.hpp"
#include "e2map_planner/mppi/critic_factory.hpp"

using namespace e2map::mppi;

namespace
{
MppiConfig testConfig(uint64_t seed = 42)
{
  MppiConfig c;
  c.batch_size = 1000;
  c.time_steps = 56;
  c.seed = seed;
  return c;
}

std::vector<Pose2D> straightPath(double x0, double x1, double theta_goal, double step = 0.05)
{
  std::vector<Pose2D> path;
  const int n = static_cast<int>(std::lround(std::abs(x1 - x0) / step));
  const double dir = x1 >= x0 ? 0.0 : M_PI;
  for (int i = 0; i <= n; ++i)
    path.push_back(Pose2D{ x0 + (x1 - x0) * i / n, 0.0, dir });
  path.back().theta = theta_goal;
  return path;
}

// Grid covering [-1, 5] x [-2, 2] at 0.05 m; `cost(x, y)` gives each cell's value.
template <typename F>
CostGrid makeGrid(F cost)
{
  CostGrid g;
  g.width = 120;
  g.height = 80;
  g.resolution = 0.05;
  g.origin_x = -1.0;
  g.origin_y = -2.0;
  g.data.resize(static_cast<size_t>(g.width * g.height));
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix)
      g.data[static_cast<size_t>(iy * g.width + ix)] =
          cost(g.origin_x + (ix + 0.5) * g.resolution, g.origin_y + (iy + 0.5) * g.resolution);
  return g;
}

// Lethal disc of radius 0.25 m, inscribed ring to 0.4 m, then costmap_2d-style inflation
// 252 exp(-10 (d - 0.4)) out to 1 m.
CostGrid obstacleGrid(double cx, double cy)
{
  return makeGrid([cx, cy](double x, double y) -> uint8_t {
    const double d = std::hypot(x - cx, y - cy);
    if (d < 0.25)
      return cost_values::kLethal;
    if (d < 0.4)
      return cost_values::kInscribed;
    if (d < 1.0)
      return static_cast<uint8_t>(std::lround(252.0 * std::exp(-10.0 * (d - 0.4))));
    return 0;
  });
}

// Emotion-like Gaussian cost blob, peak 200, sigma 0.3 m.
CostGrid blobGrid(double cx, double cy)
{
  return makeGrid([cx, cy](double x, double y) -> uint8_t {
    const double d2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
    return static_cast<uint8_t>(std::lround(200.0 * std::exp(-d2 / (2.0 * 0.09))));
  });
}

struct SimRun
{
  std::vector<RobotState> states;  ///< executed states, one per control cycle
  std::vector<Twist2D> cmds;
  int steps_to_goal = -1;          ///< first cycle within tolerance of the goal, -1 if never
  bool all_ok = true;
};

// Integrates the commands exactly with the controller's model at the controller rate.
SimRun simulate(MppiController& controller, RobotState state, const Pose2D& goal, int cycles, double tol = 0.1)
{
  SimRun run;
  const double dt = 1.0 / controller.config().controller_frequency;
  for (int k = 0; k < cycles; ++k)
  {
    const MppiResult r = controller.computeVelocity(state);
    run.all_ok = run.all_ok && r.ok();
    run.cmds.push_back(r.cmd);
    const double th = state.pose.theta;
    state.pose.x += (r.cmd.vx * std::cos(th) - r.cmd.vy * std::sin(th)) * dt;
    state.pose.y += (r.cmd.vx * std::sin(th) + r.cmd.vy * std::cos(th)) * dt;
    state.pose.theta += r.cmd.wz * dt;
    state.velocity = r.cmd;
    run.states.push_back(state);
    if (run.steps_to_goal < 0 && std::hypot(state.pose.x - goal.x, state.pose.y - goal.y) < tol)
      run.steps_to_goal = k + 1;
  }
  return run;
}

double headingError(double a, double b)
{
  return std::abs(std::remainder(a - b, 2.0 * M_PI));
}
}  // namespace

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
    path.push_back(Pose2D{ 0.05 * i, 0.0, 0.0 });
  for (int i = 1; i <= 40; ++i)
    path.push_back(Pose2D{ 2.0, 0.05 * i, M_PI / 2.0 });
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
  const Pose2D goal{ 1.0, 1.0, 0.0 };
  ASSERT_TRUE(controller.setPath({ goal }).ok());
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
    const CostGrid grid = obstacleGrid(2.0, 0.3);
    controller.setPath(path);
    controller.setCostGrid(grid);
    const SimRun run = simulate(controller, RobotState{}, path.back(), 300);
    ASSERT_TRUE(run.all_ok);
    EXPECT_GT(run.steps_to_goal, 0);
    int worst = 0;
    for (const RobotState& s : run.states)
      worst = std::max(worst, static_cast<int>(grid.costAt(s.pose.x, s.pose.y)));
    EXPECT_LT(worst, static_cast<int>(cost_values::kInscribed));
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
  const CostGrid grid = obstacleGrid(2.0, 0.3);  // the path crosses the inscribed ring
  // Without the cost map critic the robot follows the path into the inscribed ring.
  {
    MppiController blind(testConfig());
    auto critics = defaultCritics();
    critics.erase(critics.begin() + 1);  // CostMapCritic
    blind.setCritics(critics);
    blind.setPath(path);
    blind.setCostGrid(grid);
    const SimRun run = simulate(blind, RobotState{}, path.back(), 300);
    int worst = 0;
    for (const RobotState& s : run.states)
      worst = std::max(worst, static_cast<int>(grid.costAt(s.pose.x, s.pose.y)));
    EXPECT_GE(worst, static_cast<int>(cost_values::kInscribed));
  }
  MppiController controller(testConfig());
  ASSERT_TRUE(controller.setPath(path).ok());
  ASSERT_TRUE(controller.setCostGrid(grid).ok());
  const SimRun run = simulate(controller, RobotState{}, path.back(), 500);
  ASSERT_TRUE(run.all_ok);
  EXPECT_GT(run.steps_to_goal, 0);
  int worst = 0;
  double min_clearance = 1e9;
  for (const RobotState& s : run.states)
  {
    worst = std::max(worst, static_cast<int>(grid.costAt(s.pose.x, s.pose.y)));
    min_clearance = std::min(min_clearance, std::hypot(s.pose.x - 2.0, s.pose.y - 0.3));
  }
  EXPECT_LT(worst, static_cast<int>(cost_values::kInscribed));
  EXPECT_GT(min_clearance, 0.4);
}

TEST(MppiController, KeepsClearOfCostBlobBesideThePath)
{
  const auto path = straightPath(0.0, 4.0, 0.0);
  const CostGrid grid = blobGrid(2.0, 0.3);
  const auto execute = [&](bool with_cost_critic) {
    MppiController controller(testConfig());
    if (!with_cost_critic)
    {
      auto critics = defaultCritics();
      critics.erase(critics.begin() + 1);  // CostMapCritic
      controller.setCritics(critics);
    }
    controller.setPath(path);
    controller.setCostGrid(grid);
    return simulate(controller, RobotState{}, path.back(), 300);
  };
  const auto stats = [&](const SimRun& run, int* worst, double* clearance) {
    *worst = 0;
    *clearance = 1e9;
    for (const RobotState& s : run.states)
    {
      *worst = std::max(*worst, static_cast<int>(grid.costAt(s.pose.x, s.pose.y)));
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

TEST(MppiController, CommandsRespectVelocityAndAccelerationLimits)
{
  MppiConfig config = testConfig();
  config.vx_max = 0.3;
  config.vx_min = -0.1;
  config.wz_max = 0.8;
  config.ax_max = 1.0;
  config.az_max = 2.0;
  MppiController controller(config);
  const auto path = straightPath(0.0, -1.0, 0.0);  // behind: forces turning and reversing
  controller.setPath(path);
  RobotState start;
  const SimRun run = simulate(controller, start, path.back(), 200);
  ASSERT_TRUE(run.all_ok);
  Twist2D prev = start.velocity;
  const double dt = config.model_dt;
  double max_wz = 0.0;
  for (const Twist2D& c : run.cmds)
  {
    EXPECT_LE(c.vx, 0.3 + 1e-6);
    EXPECT_GE(c.vx, -0.1 - 1e-6);
    EXPECT_LE(std::abs(c.wz), 0.8 + 1e-6);
    EXPECT_EQ(c.vy, 0.0);
    EXPECT_LE(std::abs(c.vx - prev.vx), 1.0 * dt + 1e-5);
    EXPECT_LE(std::abs(c.wz - prev.wz), 2.0 * dt + 1e-5);
    max_wz = std::max(max_wz, std::abs(c.wz));
    prev = c;
  }
  EXPECT_GT(max_wz, 0.5);  // it did turn, close to the limit
}

TEST(MppiController, VelocityLimitsWinOverAccelerationLimits)
{
  MppiController controller(testConfig());
  controller.setPath(straightPath(0.0, 3.0, 0.0));
  RobotState s;
  s.velocity = Twist2D{ 1.2, 0.0, -3.0 };  // odometry beyond vx_max 0.5 and wz_max 1.9
  const MppiResult r = controller.computeVelocity(s);
  ASSERT_TRUE(r.ok());
  EXPECT_LE(r.cmd.vx, 0.5);
  EXPECT_GE(r.cmd.wz, -1.9);
}

TEST(MppiController, FixedSeedIsDeterministicAndResetRepeats)
{
  const auto path = straightPath(0.0, 2.0, 0.0);
  MppiController a(testConfig(7)), b(testConfig(7)), c(testConfig(8));
  a.setPath(path);
  b.setPath(path);
  c.setPath(path);
  RobotState s;
  s.pose.theta = 0.2;
  const MppiResult ra = a.computeVelocity(s);
  const MppiResult rb = b.computeVelocity(s);
  const MppiResult rc = c.computeVelocity(s);
  EXPECT_EQ(ra.cmd.vx, rb.cmd.vx);
  EXPECT_EQ(ra.cmd.wz, rb.cmd.wz);
  EXPECT_NE(ra.cmd.wz, rc.cmd.wz);
  a.computeVelocity(s);
  a.reset();
  const MppiResult again = a.computeVelocity(s);
  EXPECT_EQ(again.cmd.vx, ra.cmd.vx);
  EXPECT_EQ(again.cmd.wz, ra.cmd.wz);
}

TEST(MppiController, WarmStartShiftsTheSequence)
{
  MppiConfig config = testConfig();
  config.smoother_window = 0;
  MppiController controller(config);
  controller.setPath(straightPath(0.0, 3.0, 0.0));
  const MppiResult r = controller.computeVelocity(RobotState{});
  ASSERT_TRUE(r.ok());
  const ControlSequence& u = controller.controlSequence();
  ASSERT_EQ(u.time(), 56);
  // After the call the sequence starts with what was step 1; the optimal trajectory was
  // rolled out from the unshifted sequence, so its second pose advanced by u(0) * dt.
  ASSERT_EQ(r.optimal_trajectory.size(), 56u);
  const double dx1 = r.optimal_trajectory[1].x - r.optimal_trajectory[0].x;
  EXPECT_NEAR(dx1, u.vx(0) * config.model_dt, 2e-3);
  EXPECT_EQ(u.vx(54), u.vx(55));  // last value repeated
}

TEST(MppiController, SmootherReducesCommandJitter)
{
  const auto variation = [](int window) {
    MppiConfig config = testConfig();
    config.smoother_window = window;
    MppiController controller(config);
    const auto path = straightPath(0.0, 3.0, 0.0);
    controller.setPath(path);
    const SimRun run = simulate(controller, RobotState{}, path.back(), 80);
    double tv = 0.0;
    for (size_t k = 1; k < run.cmds.size(); ++k)
      tv += std::abs(run.cmds[k].wz - run.cmds[k - 1].wz);
    return tv;
  };
  const double smooth = variation(9);
  const double raw = variation(0);
  EXPECT_LT(smooth, 0.7 * raw) << smooth << " vs " << raw;
}

TEST(MppiController, ReturnsSamplesOnlyWhenAsked)
{
  MppiController controller(testConfig());
  controller.setPath(straightPath(0.0, 2.0, 0.0));
  const MppiResult plain = controller.computeVelocity(RobotState{});
  EXPECT_EQ(plain.sampled.batch(), 0);
  EXPECT_EQ(plain.sample_costs.size(), 0);
  const MppiResult full = controller.computeVelocity(RobotState{}, true);
  EXPECT_EQ(full.sampled.batch(), 1000);
  EXPECT_EQ(full.sampled.time(), 56);
  EXPECT_EQ(full.sample_costs.size(), 1000);
  EXPECT_NEAR(full.sample_costs.minCoeff(), full.min_cost, 1e-6);
}

TEST(MppiController, RefusesInvalidInputWithCodeAndMessage)
{
  MppiController controller(testConfig());
  RobotState s;
  MppiResult r = controller.computeVelocity(s);
  EXPECT_EQ(r.code, MppiCode::EmptyPath);
  EXPECT_FALSE(r.message.empty());

  EXPECT_EQ(controller.setPath({}).code, MppiCode::EmptyPath);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  MppiStatus st = controller.setPath({ Pose2D{ 0, 0, 0 }, Pose2D{ nan, 0, 0 } });
  EXPECT_EQ(st.code, MppiCode::InvalidPath);
  EXPECT_NE(st.message.find("pose 1"), std::string::npos);
  ASSERT_TRUE(controller.setPath(straightPath(0.0, 2.0, 0.0)).ok());
  EXPECT_EQ(controller.setPath({}).code, MppiCode::EmptyPath);  // old path kept

  const ControlSequence before = controller.controlSequence();
  s.pose.x = nan;
  r = controller.computeVelocity(s);
  EXPECT_EQ(r.code, MppiCode::InvalidState);
  EXPECT_STREQ(toString(r.code), "invalid_state");
  EXPECT_EQ(r.cmd.vx, 0.0);
  EXPECT_TRUE((controller.controlSequence().vx == before.vx).all());
  s.pose.x = 0.0;
  s.velocity.wz = std::numeric_limits<double>::infinity();
  EXPECT_EQ(controller.computeVelocity(s).code, MppiCode::InvalidState);
  s.velocity.wz = 0.0;
  EXPECT_TRUE(controller.computeVelocity(s).ok());  // the old path is still there

  CostGrid bad;
  bad.width = 10;
  bad.height = 10;
  bad.data.resize(99);
  EXPECT_EQ(controller.setCostGrid(bad).code, MppiCode::InvalidCostGrid);
  bad.data.resize(100);
  bad.resolution = 0.0;
  EXPECT_EQ(controller.setCostGrid(bad).code, MppiCode::InvalidCostGrid);

  MppiConfig config = testConfig();
  config.time_steps = 0;
  st = controller.configure(config);
  EXPECT_EQ(st.code, MppiCode::InvalidConfig);
  EXPECT_NE(st.message.find("time_steps"), std::string::npos);
  EXPECT_EQ(controller.config().time_steps, 56);

  EXPECT_EQ(controller.setCritics({ nullptr }).code, MppiCode::InvalidCritic);
  EXPECT_EQ(controller.critics().size(), 8u);
  ASSERT_TRUE(controller.critic("GoalCritic"));
  EXPECT_FALSE(controller.critic("nope"));
}

TEST(MppiController, ReportsNoValidControlWhenEverySampleCollides)
{
  MppiController controller(testConfig());
  controller.setPath(straightPath(0.0, 2.0, 0.0));
  controller.setCostGrid(obstacleGrid(0.0, 0.0));  // the robot sits inside the lethal disc
  const MppiResult r = controller.computeVelocity(RobotState{});
  EXPECT_EQ(r.code, MppiCode::NoValidControl);
  EXPECT_NE(r.message.find("collide"), std::string::npos);
  EXPECT_EQ(r.colliding_samples, 1000);
  EXPECT_EQ(r.cmd.vx, 0.0);
  EXPECT_EQ(r.cmd.wz, 0.0);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
