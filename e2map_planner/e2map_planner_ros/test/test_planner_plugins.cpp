// Plugin-level test of e2map_planner's pluginlib wrappers on the sample room (see the .test).
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>

#include "e2map_planner/grid_planner.hpp"
#include "plugin_test_helpers.hpp"

namespace
{
using e2map::test::pose;

/// The room's costmap and the plugin loaders (plugin_test_helpers.hpp).
class PlannerPlugins : public e2map::test::RoomCostmapTest
{
};

TEST_F(PlannerPlugins, CostmapHoldsTheRoom)
{
  const auto grid = costmap_->snapshot();
  EXPECT_EQ(grid->sizeX(), 160);
  EXPECT_EQ(grid->sizeY(), 160);
  EXPECT_DOUBLE_EQ(grid->resolution(), 0.05);
  // The table (3.2, 4.2) is lethal, the free start (1.0, 1.5) is free.
  EXPECT_EQ(grid->cost(64, 84), e2map::costmap::kLethalObstacle);
  EXPECT_EQ(grid->cost(20, 30), e2map::costmap::kFreeSpace);
  EXPECT_GT(costmap_->version(), 0u);
  EXPECT_NEAR(costmap_->inscribedRadius(), 0.18, 0.01);
}

TEST_F(PlannerPlugins, DStarEqualsAStarAndOmplIsNoBetter)
{
  auto dstar = planner("e2map_planner/DStarPlanner", "DStarPlanner");
  auto astar = planner("e2map_planner/AStarPlanner", "AStarPlanner");
  auto ompl = planner("e2map_planner/OmplPlanner", "OmplPlanner");
  std::vector<geometry_msgs::PoseStamped> pd, pa, po;
  double cd = 0.0, ca = 0.0, co = 0.0;
  std::string md, ma, mo;
  ASSERT_EQ(dstar->makePlan(pose(1.0, 1.5), pose(6.5, 6.5), 0.0, pd, cd, md), e2map::Outcome::kOk) << md;
  ASSERT_EQ(astar->makePlan(pose(1.0, 1.5), pose(6.5, 6.5), 0.0, pa, ca, ma), e2map::Outcome::kOk) << ma;
  ASSERT_EQ(ompl->makePlan(pose(1.0, 1.5), pose(6.5, 6.5), 0.0, po, co, mo), e2map::Outcome::kOk) << mo;
  EXPECT_NEAR(cd, ca, 1e-9);
  EXPECT_GE(co, ca - 1e-9);
  // Both ends exact, frame set, the cost at least the straight-line length.
  EXPECT_DOUBLE_EQ(pd.front().pose.position.x, 1.0);
  EXPECT_DOUBLE_EQ(pd.front().pose.position.y, 1.5);
  EXPECT_DOUBLE_EQ(pd.back().pose.position.x, 6.5);
  EXPECT_DOUBLE_EQ(pd.back().pose.position.y, 6.5);
  EXPECT_EQ(pd.front().header.frame_id, "map");
  EXPECT_GE(cd, std::hypot(5.5, 5.0));
  // No pose of the D* path lies on an impassable cell.
  const auto grid = costmap_->snapshot();
  for (const auto& p : pd)
  {
    e2map::Cell c;
    ASSERT_TRUE(e2map::worldToCell(grid->geometry(), p.pose.position.x, p.pose.position.y, c));
    EXPECT_LT(grid->cost(c.x, c.y), e2map::costmap::kInscribedInflatedObstacle);
  }
}

TEST_F(PlannerPlugins, FailuresComeWithCodesAndMessages)
{
  auto dstar = planner("e2map_planner/DStarPlanner", "DStarPlanner");
  std::vector<geometry_msgs::PoseStamped> plan;
  double cost = 0.0;
  std::string message;
  EXPECT_EQ(dstar->makePlan(pose(1.0, 1.5), pose(3.2, 4.2), 0.0, plan, cost, message), e2map::Outcome::kInvalidGoal);
  EXPECT_NE(message.find("blocked"), std::string::npos) << message;
  EXPECT_TRUE(plan.empty());
  EXPECT_EQ(dstar->makePlan(pose(3.2, 4.2), pose(1.0, 1.5), 0.0, plan, cost, message), e2map::Outcome::kInvalidStart);
  EXPECT_EQ(dstar->makePlan(pose(1.0, 1.5), pose(9.0, 1.0), 0.0, plan, cost, message), e2map::Outcome::kPlanOutOfMap);
  EXPECT_NE(message.find("outside"), std::string::npos) << message;
  EXPECT_EQ(dstar->makePlan(pose(1.0, 1.5), pose(2.0, 1.5, "odom"), 0.0, plan, cost, message),
            e2map::Outcome::kPlanTfError);
  geometry_msgs::PoseStamped nan_goal = pose(std::nan(""), 1.0);
  EXPECT_EQ(dstar->makePlan(pose(1.0, 1.5), nan_goal, 0.0, plan, cost, message), e2map::Outcome::kPlanFailure);
  EXPECT_TRUE(plan.empty());
  // With a tolerance the blocked goal (inside the table, 0.4 m deep at most) moves to a free cell.
  ASSERT_EQ(dstar->makePlan(pose(1.0, 1.5), pose(3.2, 4.2), 1.0, plan, cost, message), e2map::Outcome::kOk) << message;
  const auto& end = plan.back().pose.position;
  EXPECT_LE(std::hypot(end.x - 3.2, end.y - 4.2), 1.0);
}

TEST_F(PlannerPlugins, MppiFollowsTheDStarPlan)
{
  auto dstar = planner("e2map_planner/DStarPlanner", "DStarPlanner");
  std::vector<geometry_msgs::PoseStamped> plan;
  double cost = 0.0;
  std::string message;
  ASSERT_EQ(dstar->makePlan(pose(1.0, 1.5), pose(3.0, 1.5), 0.0, plan, cost, message), e2map::Outcome::kOk);
  std::shared_ptr<e2map::LocalController> mppi = controller("e2map_planner/MppiController", "MppiController");
  ASSERT_TRUE(mppi->setPlan(plan));
  EXPECT_FALSE(mppi->setPlan({}));
  geometry_msgs::Twist velocity;
  geometry_msgs::Twist cmd;
  e2map::Outcome code = e2map::Outcome::kOk;
  for (int i = 0; i < 5; ++i)
  {
    code = mppi->computeVelocityCommands(pose(1.0, 1.5), velocity, cmd, message);
    ASSERT_EQ(code, e2map::Outcome::kOk) << message;
    velocity = cmd;
  }
  // The plan runs straight along +x: the robot drives forward, within the limits.
  EXPECT_GT(cmd.linear.x, 0.05);
  EXPECT_LE(cmd.linear.x, 0.5 + 1e-6);
  EXPECT_LT(std::fabs(cmd.angular.z), 1.9 + 1e-6);
  EXPECT_EQ(mppi->localPlan().size(), 15u);  // authors' preset: 15 steps
}
}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_planner_plugins");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
