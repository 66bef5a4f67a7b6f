// MPPI controller (Williams et al. 2017), fixed seeds: velocity and acceleration limits,
// determinism, warm start, smoothing, sample output, refusal of bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "e2map_planner/mppi/controller.hpp"
#include "e2map_planner/mppi/critic_factory.hpp"
#include "test_mppi_helpers.hpp"

using namespace e2map::mppi;
using namespace e2map::mppi::test;
namespace costmap = e2map::costmap;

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
  s.velocity = Twist2D{1.2, 0.0, -3.0};  // odometry beyond vx_max 0.5 and wz_max 1.9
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
  EXPECT_EQ(r.code, MppiCode::kEmptyPath);
  EXPECT_FALSE(r.message.empty());

  EXPECT_EQ(controller.setPath({}).code, MppiCode::kEmptyPath);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  e2map::Result<MppiCode> st = controller.setPath({Pose2D{0, 0, 0}, Pose2D{nan, 0, 0}});
  EXPECT_EQ(st.code, MppiCode::kInvalidPath);
  EXPECT_NE(st.message.find("pose 1"), std::string::npos);
  ASSERT_TRUE(controller.setPath(straightPath(0.0, 2.0, 0.0)).ok());
  EXPECT_EQ(controller.setPath({}).code, MppiCode::kEmptyPath);  // old path kept

  const ControlSequence before = controller.controlSequence();
  s.pose.x = nan;
  r = controller.computeVelocity(s);
  EXPECT_EQ(r.code, MppiCode::kInvalidState);
  EXPECT_STREQ(toString(r.code), "invalid_state");
  EXPECT_EQ(r.cmd.vx, 0.0);
  EXPECT_TRUE((controller.controlSequence().vx == before.vx).all());
  s.pose.x = 0.0;
  s.velocity.wz = std::numeric_limits<double>::infinity();
  EXPECT_EQ(controller.computeVelocity(s).code, MppiCode::kInvalidState);
  s.velocity.wz = 0.0;
  EXPECT_TRUE(controller.computeVelocity(s).ok());  // the old path is still there

  EXPECT_EQ(controller.setCostmap(nullptr).code, MppiCode::kInvalidCostGrid);
  const e2map::Result<MppiCode> empty = controller.setCostmap(std::make_shared<Costmap2D>());
  EXPECT_EQ(empty.code, MppiCode::kInvalidCostGrid);
  EXPECT_NE(empty.message.find("0 x 0"), std::string::npos) << empty.message;
  EXPECT_EQ(controller.setCostmap(std::make_shared<Costmap2D>(10, 0, 0.05, 0.0, 0.0)).code, MppiCode::kInvalidCostGrid);
  EXPECT_TRUE(controller.setCostmap(obstacleGrid(3.0, 0.0)).ok());
  EXPECT_STREQ(toString(MppiCode::kOk), "ok");

  MppiConfig config = testConfig();
  config.time_steps = 0;
  st = controller.configure(config);
  EXPECT_EQ(st.code, MppiCode::kInvalidConfig);
  EXPECT_NE(st.message.find("time_steps"), std::string::npos);
  EXPECT_EQ(controller.config().time_steps, 56);

  EXPECT_EQ(controller.setCritics({nullptr}).code, MppiCode::kInvalidCritic);
  EXPECT_EQ(controller.critics().size(), 8u);
  ASSERT_TRUE(controller.critic("GoalCritic"));
  EXPECT_FALSE(controller.critic("nope"));
}

TEST(MppiController, ReportsNoValidControlWhenEverySampleCollides)
{
  MppiController controller(testConfig());
  controller.setPath(straightPath(0.0, 2.0, 0.0));
  controller.setCostmap(obstacleGrid(0.0, 0.0));  // the robot sits inside the lethal disc
  const MppiResult r = controller.computeVelocity(RobotState{});
  EXPECT_EQ(r.code, MppiCode::kNoValidControl);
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
