// rostest: a costmap_2d-style local costmap YAML (costmap_2d_style.yaml: footprint as a string,
// footprint_padding, rolling_window, observation_persistence, track_unknown_space) loads
// unchanged and behaves as documented in e2map_core_ros/README.md. The robot pose is a static
// odom -> base_link transform the test moves; a laser in base_link sees one point straight ahead.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include <geometry_msgs/TransformStamped.h>
#include <map_msgs/OccupancyGridUpdate.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_srvs/Empty.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include "e2map_core_ros/costmap/layered_costmap_ros.hpp"

using namespace e2map::costmap;

namespace
{
class Costmap2dStyle : public ::testing::Test
{
protected:
  void SetUp() override
  {
    moveRobot(0.0, 0.0);
    scan_pub_ = nh_.advertise<sensor_msgs::LaserScan>("scan", 5);
    updates_sub_ = ros::NodeHandle("~").subscribe<map_msgs::OccupancyGridUpdate>(
        "local_costmap/costmap_updates", 5, [this](const map_msgs::OccupancyGridUpdate::ConstPtr&) { ++updates_; });
    costmap_ = std::make_unique<LayeredCostmapROS>(ros::NodeHandle("~local_costmap"), &tf_);
    spinner_.start();
    costmap_->startUpdateThread();
  }
  void TearDown() override
  {
    if (costmap_)
    {
      costmap_->stopUpdateThread();
    }
  }

  void moveRobot(double x, double y)
  {
    geometry_msgs::TransformStamped t;
    t.header.stamp = ros::Time::now();
    t.header.frame_id = "odom";
    t.child_frame_id = "base_link";
    t.transform.translation.x = x;
    t.transform.translation.y = y;
    t.transform.rotation.w = 1.0;
    broadcaster_.sendTransform(t);
  }

  void publishScan(float range)
  {
    sensor_msgs::LaserScan s;
    s.header.frame_id = "base_link";
    s.header.stamp = ros::Time::now();
    s.angle_increment = 0.01f;
    s.range_min = 0.05f;
    s.range_max = 4.0f;
    s.ranges = {range};
    scan_pub_.publish(s);
  }

  // master cost at a world point (odom), under the costmap's lock
  std::uint8_t costAt(double x, double y)
  {
    std::lock_guard<std::recursive_mutex> lock(costmap_->mutex());
    return costmap_->costmap().costAt(x, y);
  }

  // Wait (10 s at most) until `condition` holds, publishing a scan of `range` meanwhile when > 0.
  bool waitFor(const std::function<bool()>& condition, float range = -1.0f)
  {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(10.0);
    while (ros::WallTime::now() < end && ros::ok())
    {
      if (range > 0.0f)
      {
        publishScan(range);
      }
      if (condition())
      {
        return true;
      }
      ros::WallDuration(0.05).sleep();
    }
    return condition();
  }

  ros::NodeHandle nh_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_{tf_};
  tf2_ros::StaticTransformBroadcaster broadcaster_;
  ros::Publisher scan_pub_;
  ros::Subscriber updates_sub_;
  std::atomic<int> updates_{0};
  ros::AsyncSpinner spinner_{2};
  std::unique_ptr<LayeredCostmapROS> costmap_;
};
}  // namespace

TEST_F(Costmap2dStyle, LoadsAndBehavesAsDocumented)
{
  // footprint from the string, padded by 0.05 m away from 0 on each axis
  ASSERT_EQ(costmap_->footprint().size(), 4u);
  EXPECT_DOUBLE_EQ(costmap_->footprint()[0].x, 0.30);
  EXPECT_DOUBLE_EQ(costmap_->footprint()[0].y, 0.25);
  EXPECT_DOUBLE_EQ(costmap_->footprint()[2].x, -0.30);
  EXPECT_DOUBLE_EQ(costmap_->unpaddedFootprint()[0].x, 0.25);
  EXPECT_NEAR(costmap_->inscribedRadius(), 0.25, 1e-9);
  EXPECT_TRUE(costmap_->rollingWindow());

  // rolling window: 3 m x 3 m (width / height in metres) around the robot
  ASSERT_TRUE(waitFor([&] {
    std::lock_guard<std::recursive_mutex> lock(costmap_->mutex());
    return costmap_->costmap().sizeX() == 60 && std::abs(costmap_->costmap().originX() + 1.5) < 1e-6;
  }));
  // track_unknown_space: nothing seen yet is unknown
  EXPECT_EQ(costmap_->costmap().defaultValue(), kNoInformation);
  EXPECT_EQ(costAt(1.0, 1.0), kNoInformation);

  // an obstacle 1.0 m ahead: lethal, inflated around, the ray before it free
  ASSERT_TRUE(waitFor([&] { return costAt(1.025, 0.025) == kLethalObstacle; }, 1.0f));
  EXPECT_EQ(costAt(0.525, 0.025), kFreeSpace);
  EXPECT_GE(costAt(0.925, 0.025), 1);  // inflated

  // observation_persistence 1 s: a scan through the old hit (range 1.31 m) clears the cell, but
  // the kept scan marks it again until it is older than 1 s; then it is free
  for (int i = 0; i < 5; ++i)
  {
    publishScan(1.31f);
    ros::WallDuration(0.05).sleep();
  }
  ASSERT_TRUE(waitFor([&] { return costAt(1.325, 0.025) == kLethalObstacle; }, 1.31f));
  EXPECT_EQ(costAt(1.025, 0.025), kLethalObstacle);  // still kept
  ASSERT_TRUE(waitFor([&] { return costAt(1.025, 0.025) == kFreeSpace; }, 1.31f));
  EXPECT_GT(updates_.load(), 0);  // costmap_updates carried the changed windows

  // footprint clearing: a point 0.2 m ahead is inside the padded footprint (x up to 0.30 m)
  for (int i = 0; i < 10; ++i)
  {
    publishScan(0.2f);
    ros::WallDuration(0.05).sleep();
  }
  ros::WallDuration(1.2).sleep();  // the 1.31 m scans expire, only the 0.2 m ones are kept
  EXPECT_NE(costAt(0.225, 0.025), kLethalObstacle);

  // the window follows the robot: moved 1 m along x, the map's origin moves with it
  moveRobot(1.0, 0.0);
  ASSERT_TRUE(waitFor([&] {
    std::lock_guard<std::recursive_mutex> lock(costmap_->mutex());
    return std::abs(costmap_->costmap().originX() + 0.5) < 1e-6;
  }));
}

TEST_F(Costmap2dStyle, ResetServicesClearTheObstacles)
{
  ASSERT_TRUE(waitFor([&] { return costAt(1.025, 0.025) == kLethalObstacle; }, 1.0f));
  std_srvs::Empty srv;
  ASSERT_TRUE(ros::service::waitForService(ros::this_node::getName() + "/local_costmap/reset_layers", 5000));
  ASSERT_TRUE(ros::service::call(ros::this_node::getName() + "/local_costmap/reset_layers", srv));
  ASSERT_TRUE(waitFor([&] { return costAt(1.025, 0.025) == kNoInformation; }));
  ASSERT_TRUE(waitFor([&] { return costAt(1.025, 0.025) == kLethalObstacle; }, 1.0f));
  ASSERT_TRUE(ros::service::call(ros::this_node::getName() + "/local_costmap/obstacle_layer/reset", srv));
  ASSERT_TRUE(waitFor([&] { return costAt(1.025, 0.025) == kNoInformation; }));
}

int main(int argc, char** argv)
{
  ros::init(argc, argv, "costmap_2d_style");
  testing::InitGoogleTest(&argc, argv);
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
