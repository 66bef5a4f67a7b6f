// dynamic_reconfigure of the navigation plugins (see the .test): a value set through the
// plugin's ~<name>/set_parameters service is what the next makePlan() / control cycle uses.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <dynamic_reconfigure/Reconfigure.h>
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>

#include "plugin_test_helpers.hpp"

namespace
{
using e2map::test::pose;

/// Sets double parameters through <ns>/set_parameters (as dynparam set does); the values
/// the server accepted come back in `applied`.
bool setDoubles(const std::string& ns, const std::vector<std::pair<std::string, double>>& values,
                dynamic_reconfigure::Config* applied = nullptr)
{
  dynamic_reconfigure::Reconfigure srv;
  for (const auto& kv : values)
  {
    dynamic_reconfigure::DoubleParameter p;
    p.name = kv.first;
    p.value = kv.second;
    srv.request.config.doubles.push_back(p);
  }
  if (!ros::service::waitForService(ns + "/set_parameters", ros::Duration(5.0)) ||
      !ros::service::call(ns + "/set_parameters", srv))
  {
    return false;
  }
  if (applied)
  {
    *applied = srv.response.config;
  }
  return true;
}

double valueOf(const dynamic_reconfigure::Config& config, const std::string& name)
{
  for (const auto& p : config.doubles)
  {
    if (p.name == name)
    {
      return p.value;
    }
  }
  return std::nan("");
}

/// The room's costmap and the plugin loaders (plugin_test_helpers.hpp), plus a spinner for
/// the reconfigure services.
class PluginReconfigure : public e2map::test::RoomCostmapTest
{
protected:
  /// Five control cycles from a reset controller at (1.0, 1.5); the last command's vx, wz.
  std::pair<double, double> drive(e2map::LocalController& mppi)
  {
    mppi.reset();
    geometry_msgs::Twist velocity;
    geometry_msgs::Twist cmd;
    std::string message;
    for (int i = 0; i < 5; ++i)
    {
      EXPECT_EQ(mppi.computeVelocityCommands(pose(1.0, 1.5), velocity, cmd, message), e2map::Outcome::kOk) << message;
      velocity = cmd;
    }
    return {cmd.linear.x, cmd.angular.z};
  }

  ros::AsyncSpinner spinner_{1};
};

TEST_F(PluginReconfigure, GridPlannerUsesTheNewCostWeight)
{
  spinner_.start();
  std::shared_ptr<e2map::GlobalPlanner> dstar = planner("e2map_planner/DStarPlanner", "DStarPlanner");
  std::vector<geometry_msgs::PoseStamped> plan;
  double weighted = 0.0;
  double plain = 0.0;
  std::string message;
  // Along the wall the inflation cost counts with cost_weight 25 (config/navigation.yaml).
  ASSERT_EQ(dstar->makePlan(pose(1.0, 1.5), pose(6.5, 6.5), 0.0, plan, weighted, message), e2map::Outcome::kOk);
  dynamic_reconfigure::Config applied;
  ASSERT_TRUE(setDoubles(ros::this_node::getName() + "/DStarPlanner", {{"cost_weight", 0.0}}, &applied));
  EXPECT_DOUBLE_EQ(valueOf(applied, "cost_weight"), 0.0);
  ASSERT_EQ(dstar->makePlan(pose(1.0, 1.5), pose(6.5, 6.5), 0.0, plan, plain, message), e2map::Outcome::kOk);
  EXPECT_LT(plain, weighted - 1e-6);  // cost_weight 0: the cost is the path length alone
  double length = 0.0;
  for (std::size_t i = 1; i < plan.size(); ++i)
  {
    length += std::hypot(plan[i].pose.position.x - plan[i - 1].pose.position.x,
                         plan[i].pose.position.y - plan[i - 1].pose.position.y);
  }
  EXPECT_NEAR(plain, length, 0.1);
  ASSERT_TRUE(setDoubles(ros::this_node::getName() + "/DStarPlanner", {{"cost_weight", 25.0}}));
  double again = 0.0;
  ASSERT_EQ(dstar->makePlan(pose(1.0, 1.5), pose(6.5, 6.5), 0.0, plan, again, message), e2map::Outcome::kOk);
  EXPECT_NEAR(again, weighted, 1e-9);
}

TEST_F(PluginReconfigure, MppiUsesTheNewVelocityLimitAndCriticWeights)
{
  spinner_.start();
  std::shared_ptr<e2map::GlobalPlanner> dstar = planner("e2map_planner/DStarPlanner", "DStarPlanner");
  std::vector<geometry_msgs::PoseStamped> plan;
  double cost = 0.0;
  std::string message;
  ASSERT_EQ(dstar->makePlan(pose(1.0, 1.5), pose(3.0, 1.5), 0.0, plan, cost, message), e2map::Outcome::kOk);
  std::shared_ptr<e2map::LocalController> mppi = controller("e2map_planner/MppiController", "MppiController");
  ASSERT_TRUE(mppi->setPlan(plan));
  const std::string ns = ros::this_node::getName() + "/MppiController";

  const auto before = drive(*mppi);
  EXPECT_GT(before.first, 0.2);  // the authors' preset drives at up to 0.5 m/s
  dynamic_reconfigure::Config applied;
  ASSERT_TRUE(setDoubles(ns, {{"vx_max", 0.15}}, &applied));
  EXPECT_DOUBLE_EQ(valueOf(applied, "vx_max"), 0.15);
  EXPECT_DOUBLE_EQ(valueOf(applied, "vx_min"), -0.2);  // start values are the node's parameters
  const auto slow = drive(*mppi);
  EXPECT_LE(slow.first, 0.15 + 1e-6);
  EXPECT_GT(slow.first, 0.0);

  // The same seed and state give the same command; other critic weights give another one,
  // and the old weights the old command again.
  ASSERT_TRUE(setDoubles(ns, {{"vx_max", 0.5}}));
  const auto reference = drive(*mppi);
  EXPECT_NEAR(reference.first, before.first, 1e-9);
  ASSERT_TRUE(setDoubles(ns, {{"path_follow_critic_weight", 0.0},
                              {"path_align_critic_weight", 0.0},
                              {"path_angle_critic_weight", 0.0},
                              {"prefer_forward_critic_weight", 500.0}}));
  const auto reweighted = drive(*mppi);
  EXPECT_GT(std::fabs(reweighted.first - reference.first) + std::fabs(reweighted.second - reference.second), 1e-4);
  std::vector<std::pair<std::string, double>> old_weights;
  for (const char* key : {"path_follow_critic_weight", "path_align_critic_weight", "path_angle_critic_weight",
                          "prefer_forward_critic_weight"})
  {
    old_weights.emplace_back(key, valueOf(applied, key));  // the critics' own start values
    EXPECT_GT(old_weights.back().second, 0.0) << key;
  }
  ASSERT_TRUE(setDoubles(ns, old_weights));
  const auto restored = drive(*mppi);
  EXPECT_NEAR(restored.first, reference.first, 1e-9);
  EXPECT_NEAR(restored.second, reference.second, 1e-9);
}
TEST_F(PluginReconfigure, EmotionLayerWeightScalesTheMasterCost)
{
  spinner_.start();
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<nav_msgs::OccupancyGrid>("/test_emotion_cost", 1, true);
  nav_msgs::OccupancyGrid cost;  // the room's geometry, server cost 50 in one free cell
  cost.header.frame_id = "map";
  cost.info.resolution = 0.05f;
  cost.info.width = 160;
  cost.info.height = 160;
  cost.info.origin.orientation.w = 1.0;
  cost.data.assign(160 * 160, 0);
  const std::size_t cell = 30 * 160 + 20;  // (1.0, 1.5): free in the room
  cost.data[cell] = 50;
  pub.publish(cost);
  e2map::NavigationCostmap emotion(ros::NodeHandle("~emotion_costmap"), tf_);
  std::string error;
  auto masterCost = [&]() {
    EXPECT_TRUE(emotion.updateAt(1.0, 1.5, 0.0, nullptr, &error)) << error;
    return emotion.snapshot() ? static_cast<int>(emotion.snapshot()->cells()[cell]) : -1;
  };
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(10.0);
  while (masterCost() != 127 && ros::WallTime::now() < deadline)
  {
    ros::WallDuration(0.05).sleep();
  }
  ASSERT_EQ(masterCost(), 127);  // round(50 * 252 / 99 * 1.0)
  ASSERT_TRUE(setDoubles(ros::this_node::getName() + "/emotion_costmap/emotion_layer", {{"weight", 0.5}}));
  EXPECT_EQ(masterCost(), 64);  // round(50 * 252 / 99 * 0.5)
  ASSERT_TRUE(setDoubles(ros::this_node::getName() + "/emotion_costmap/emotion_layer", {{"weight", 3.0}}));
  EXPECT_EQ(masterCost(), 252);  // capped below lethal
}
}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_plugin_reconfigure");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
