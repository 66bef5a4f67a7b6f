// MPPI critics (Williams et al. 2017) on hand-made trajectories: exact expected costs.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "e2map_planner/mppi/critic_factory.hpp"
#include "e2map_planner/mppi/critics.hpp"

using namespace e2map::mppi;
namespace costmap = e2map::costmap;

namespace
{
// Two samples of four steps, dt 0.1 s:
//   A: straight along +x at 1 m/s, poses (0.1,0) .. (0.4,0), yaw 0;
//   B: (0.1,0), (0.2,0.1), (0.2,0.2), (0.2,0.3), yaw 2.5 pi, vx 1, -0.5, 0.6, 2.0, wz 0, 3, 0, 0.
struct Fixture
{
  RobotState state;
  Trajectories traj;
  ControlArrays vel;
  PathArrays path;
  Pose2D goal{5.0, 0.0, 0.0};
  MppiConfig config;
  Eigen::Array<bool, Eigen::Dynamic, 1> collision = Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(2, false);
  int furthest = -1;
  // 10 x 10 grid, 0.1 m cells, cell centres at multiples of 0.1 m.
  costmap::Costmap2D grid{10, 10, 0.1, -0.05, -0.55};
  bool use_grid = false;

  Fixture()
  {
    traj.resize(2, 4);
    traj.x << 0.1f, 0.2f, 0.3f, 0.4f, 0.1f, 0.2f, 0.2f, 0.2f;
    traj.y << 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.1f, 0.2f, 0.3f;
    traj.yaw.row(0).setZero();
    traj.yaw.row(1).setConstant(static_cast<float>(2.5 * M_PI));
    vel.resize(2, 4);
    vel.vx << 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, -0.5f, 0.6f, 2.0f;
    vel.vy.setZero();
    vel.wz << 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 3.0f, 0.0f, 0.0f;
    path.x = Eigen::ArrayXf::LinSpaced(11, 0.0f, 1.0f);
    path.y = Eigen::ArrayXf::Zero(11);
    path.yaw = Eigen::ArrayXf::Zero(11);
  }

  void setCell(int ix, int iy, uint8_t v) { grid.setCost(ix, iy, v); }

  Eigen::ArrayXf run(Critic& critic)
  {
    Eigen::ArrayXf costs = Eigen::ArrayXf::Zero(2);
    collision.setConstant(false);
    furthest = -1;
    CriticData data{state,  traj,      vel,     path, goal, use_grid ? &grid : nullptr, 0.1f, MotionModel::kDiffDrive,
                    config, collision, furthest};
    critic.score(data, costs);
    return costs;
  }
};

constexpr float kTol = 1e-4f;
}  // namespace

TEST(MppiCritics, ConstraintCriticPenalisesEachExcessTimesDt)
{
  Fixture f;
  ConstraintCritic critic;
  const Eigen::ArrayXf c = f.run(critic);
  // A: 4 x (1 - 0.5) x 0.1 = 0.2, x weight 40.
  EXPECT_NEAR(c(0), 8.0f, kTol);
  // B: (0.5 + (-0.35 + 0.5) + (3 - 1.9) + 0.1 + 1.5) x 0.1 = 0.335, x 40.
  EXPECT_NEAR(c(1), 13.4f, kTol);
}

TEST(MppiCritics, PreferForwardCriticPenalisesReverseOnly)
{
  Fixture f;
  PreferForwardCritic critic;
  const Eigen::ArrayXf c = f.run(critic);
  EXPECT_NEAR(c(0), 0.0f, kTol);
  EXPECT_NEAR(c(1), 2.5f, kTol);   // 0.5 m/s x 0.1 s x 50
  f.goal = Pose2D{0.3, 0.0, 0.0};  // near the goal: reversing is allowed
  EXPECT_NEAR(f.run(critic)(1), 0.0f, kTol);
}

TEST(MppiCritics, GoalCriticMeanDistanceNearGoalOnly)
{
  Fixture f;
  GoalCritic critic;
  EXPECT_NEAR(f.run(critic)(0), 0.0f, kTol);  // goal 5 m away > 1.4 m
  f.goal = Pose2D{0.4, 0.0, 0.0};
  const Eigen::ArrayXf c = f.run(critic);
  EXPECT_NEAR(c(0), 7.5f, kTol);  // mean(0.3, 0.2, 0.1, 0) x 50
  const double b = (0.3 + std::sqrt(0.05) + std::sqrt(0.08) + std::sqrt(0.13)) / 4.0 * 50.0;
  EXPECT_NEAR(c(1), b, 1e-4);
  ASSERT_TRUE(critic.configure("goal", {{"power", 2.0}}));
  EXPECT_NEAR(f.run(critic)(0), 50.0f * 0.15f * 0.15f, kTol);
}

TEST(MppiCritics, GoalAngleCriticWrapsAngles)
{
  Fixture f;
  GoalAngleCritic critic;
  f.goal = Pose2D{0.4, 0.0, M_PI / 2.0};
  const Eigen::ArrayXf c = f.run(critic);
  EXPECT_NEAR(c(0), 30.0 * M_PI / 2.0, 1e-4);  // |0 - pi/2| x 30
  EXPECT_NEAR(c(1), 0.0f, 1e-4);               // 2.5 pi == pi/2 after wrapping
  f.goal = Pose2D{1.0, 0.0, M_PI / 2.0};       // 1 m > threshold 0.5 m
  EXPECT_NEAR(f.run(critic)(0), 0.0f, kTol);
}

TEST(MppiCritics, PathFollowCriticTargetsPointAheadOfFurthest)
{
  Fixture f;
  PathFollowCritic critic;
  const Eigen::ArrayXf c = f.run(critic);
  // Furthest reached point: index 4 (A ends at (0.4, 0)); target index 4 + 6 = 10 = (1, 0).
  EXPECT_EQ(f.furthest, 4);
  EXPECT_NEAR(c(0), 30.0f, kTol);                   // 0.6 m x 50
  EXPECT_NEAR(c(1), 50.0 * std::sqrt(0.73), 1e-4);  // |(0.2,0.3)-(1,0)| x 50
  ASSERT_TRUE(critic.configure("follow", {{"offset_from_furthest", 2.0}}));
  EXPECT_NEAR(f.run(critic)(0), 10.0f, kTol);  // target (0.6, 0): 0.2 m x 50
  f.goal = Pose2D{1.0, 0.0, 0.0};              // 1 m < 1.4 m: goal critics take over
  EXPECT_NEAR(f.run(critic)(0), 0.0f, kTol);
}

TEST(MppiCritics, PathAlignCriticMeanDistanceToPath)
{
  Fixture f;
  PathAlignCritic critic;
  Eigen::ArrayXf c = f.run(critic);
  // Default step 4: only the last pose counts: A on the path, B 0.3 m off.
  EXPECT_NEAR(c(0), 0.0f, kTol);
  EXPECT_NEAR(c(1), 9.0f, kTol);  // 0.3 m x 30
  ASSERT_TRUE(critic.configure("align", {{"trajectory_point_step", 1.0}}));
  c = f.run(critic);
  EXPECT_NEAR(c(1), 4.5f, kTol);  // mean(0, 0.1, 0.2, 0.3) x 30
  // A blocked path window (all path cells lethal): the critic steps aside.
  f.use_grid = true;
  for (int ix = 0; ix < 10; ++ix)
    f.setCell(ix, 5, costmap::kLethalObstacle);
  EXPECT_NEAR(f.run(critic)(1), 0.0f, kTol);
}

TEST(MppiCritics, PathAngleCriticActsOnlyWhenFacingAway)
{
  Fixture f;
  PathAngleCritic critic;
  EXPECT_NEAR(f.run(critic)(1), 0.0f, kTol);  // robot heading 0 faces the path target
  f.state.pose.theta = M_PI;                  // facing away from it
  const Eigen::ArrayXf c = f.run(critic);
  // Target = path[4 + 4] = (0.8, 0). A ends at (0.4, 0) heading 0 straight at it.
  EXPECT_NEAR(c(0), 0.0f, kTol);
  // B ends at (0.2, 0.3) heading pi/2 (2.5 pi): error |atan2(-0.3, 0.6) - pi/2|.
  const double err = std::abs(std::atan2(-0.3, 0.6) - M_PI / 2.0);
  EXPECT_NEAR(c(1), 22.0 * err, 1e-4);
  ASSERT_TRUE(critic.configure("angle", {{"forward_preference", 0.0}}));
  EXPECT_NEAR(f.run(critic)(1), 0.0f, kTol);                 // reversing towards the target is fine now
  f.state.pose.theta = M_PI / 2.0;                           // sideways: 90 degrees off either way
  EXPECT_NEAR(f.run(critic)(1), 22.0 * (M_PI - err), 1e-4);  // min(err, pi - err)
}

TEST(MppiCritics, CostMapCriticMeanCostAndCollisions)
{
  Fixture f;
  CostMapCritic critic;
  EXPECT_NEAR(f.run(critic)(0), 0.0f, kTol);  // no grid: nothing added
  f.use_grid = true;
  f.setCell(2, 5, 126);
  f.setCell(3, 5, costmap::kMaxNonObstacle);
  f.setCell(2, 6, 63);
  f.setCell(2, 8, costmap::kLethalObstacle);
  Eigen::ArrayXf c = f.run(critic);
  EXPECT_NEAR(c(0), 37.5f, kTol);  // mean(0, 0.5, 1, 0) x 100
  EXPECT_FALSE(f.collision(0));
  EXPECT_NEAR(c(1), 1.0e6f, 1.0f);  // lethal cell: collision cost
  EXPECT_TRUE(f.collision(1));
  // Unknown cells collide by default, cost unknown_cost / 252 when allowed.
  f.setCell(2, 8, costmap::kNoInformation);
  EXPECT_TRUE(f.run(critic)(1) >= 1.0e6f);
  ASSERT_TRUE(critic.configure("cost", {{"allow_unknown", 1.0}}));
  c = f.run(critic);
  EXPECT_NEAR(c(1), 31.25f, kTol);  // mean(0, 0.25, 0, 1) x 100
  EXPECT_FALSE(f.collision(1));
  // Inscribed cells are lethal by default; with lethal_threshold 254 they cost min(253, 252) / 252.
  f.setCell(2, 8, costmap::kInscribedInflatedObstacle);
  EXPECT_TRUE(f.run(critic)(1) >= 1.0e6f);
  ASSERT_TRUE(critic.configure("cost", {{"lethal_threshold", static_cast<double>(costmap::kLethalObstacle)}}));
  EXPECT_NEAR(f.run(critic)(1), (0.25f + 1.0f) / 4.0f * 100.0f, kTol);
  // Points off the grid count as unknown.
  f.traj.y(0, 3) = 5.0f;
  ASSERT_TRUE(critic.configure("cost", {{"allow_unknown", 0.0}}));
  f.run(critic);
  EXPECT_TRUE(f.collision(0));
}

TEST(MppiCritics, ConfigureRefusesBadParametersAndKeepsOldOnes)
{
  GoalCritic critic;
  std::string error;
  EXPECT_FALSE(critic.configure("goal", {{"wieght", 1.0}}, &error));
  EXPECT_NE(error.find("unknown parameter 'wieght'"), std::string::npos);
  EXPECT_FALSE(critic.configure("goal", {{"weight", std::numeric_limits<double>::quiet_NaN()}}, &error));
  EXPECT_FALSE(critic.configure("goal", {{"weight", -1.0}}, &error));
  EXPECT_FALSE(critic.configure("goal", {{"power", 0.0}}, &error));
  EXPECT_DOUBLE_EQ(critic.parameter("weight"), 50.0);
  EXPECT_EQ(critic.name(), "GoalCritic");
  EXPECT_TRUE(critic.configure("my_goal", {{"weight", 2.5}}, &error));
  EXPECT_EQ(critic.name(), "my_goal");
  EXPECT_DOUBLE_EQ(critic.parameter("weight"), 2.5);
  CostMapCritic cost;
  EXPECT_FALSE(cost.configure("cost", {{"lethal_threshold", 300.0}}, &error));
}

TEST(MppiCritics, FactoryCreatesEveryTypeByNameAndPluginName)
{
  for (const std::string& type : availableCriticTypes())
  {
    auto c = createCritic(type);
    ASSERT_TRUE(c) << type;
    EXPECT_EQ(c->type(), type);
    auto p = createCritic("e2map_mppi/" + type);
    ASSERT_TRUE(p) << type;
    EXPECT_EQ(p->type(), type);
  }
  EXPECT_FALSE(createCritic("NoSuchCritic"));
  EXPECT_EQ(defaultCritics().size(), 8u);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
