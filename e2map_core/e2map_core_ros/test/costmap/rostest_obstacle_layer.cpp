// rostest: the obstacle layer marks and clears from a LaserScan, with the laser placed in
// the map by a static tf (1.025, 1.025, 0.2), i.e. in cell (20, 20) of a 0.05 m grid.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "e2map_core_ros/costmap/layered_costmap_ros.hpp"

using namespace e2map::costmap;

namespace
{
sensor_msgs::LaserScan scan(float range)
{
  sensor_msgs::LaserScan s;
  s.header.frame_id = "base_laser";
  s.header.stamp = ros::Time::now();
  s.angle_min = 0.0f;
  s.angle_max = 0.0f;
  s.angle_increment = 0.01f;
  s.range_min = 0.05f;
  s.range_max = 4.0f;
  s.ranges = {range};
  return s;
}

// A cloud in the laser frame with the given (x, y, z) points.
sensor_msgs::PointCloud2 cloud(const std::vector<std::array<float, 3>>& points)
{
  sensor_msgs::PointCloud2 c;
  c.header.frame_id = "base_laser";
  c.header.stamp = ros::Time::now();
  sensor_msgs::PointCloud2Modifier mod(c);
  mod.setPointCloud2FieldsByString(1, "xyz");
  mod.resize(points.size());
  sensor_msgs::PointCloud2Iterator<float> x(c, "x");
  sensor_msgs::PointCloud2Iterator<float> y(c, "y");
  sensor_msgs::PointCloud2Iterator<float> z(c, "z");
  for (const auto& p : points)
  {
    *x = p[0];
    *y = p[1];
    *z = p[2];
    ++x;
    ++y;
    ++z;
  }
  return c;
}

// Publish scans until the master cell (x, y) has `cost` (10 s at most).
bool publishUntil(LayeredCostmapROS& costmap, ros::Publisher& pub, float range, int x, int y, std::uint8_t cost)
{
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(10.0);
  while (ros::ok() && ros::WallTime::now() < end)
  {
    pub.publish(scan(range));
    ros::WallDuration(0.05).sleep();
    ros::spinOnce();
    costmap.updateMap(1.0, 1.0, 0.0);
    if (costmap.costmap().cost(x, y) == cost)
    {
      return true;
    }
  }
  return false;
}
}  // namespace

TEST(ObstacleLayer, MarksAndClearsFromLaserScan)
{
  ros::NodeHandle nh;
  tf2_ros::Buffer tf;
  tf2_ros::TransformListener listener(tf);
  LayeredCostmapROS costmap(ros::NodeHandle("~costmap"), &tf);
  ASSERT_TRUE(costmap.errors().empty());
  ASSERT_EQ(costmap.layeredCostmap().layers().size(), 1u);
  ros::Publisher cloud_pub = nh.advertise<sensor_msgs::PointCloud2>("/cloud", 5);
  const Costmap2D& m = costmap.costmap();
  ASSERT_EQ(m.sizeX(), 60);

  ros::Publisher pub = nh.advertise<sensor_msgs::LaserScan>("/scan", 5);
  // an obstacle 0.5 m ahead: cell (30, 20)
  ASSERT_TRUE(publishUntil(costmap, pub, 0.5f, 30, 20, kLethalObstacle));
  EXPECT_EQ(m.cost(29, 20), kFreeSpace);
  EXPECT_EQ(m.cost(30, 21), kFreeSpace);
  costmap.takeChangedCells();

  // it moved to 1.0 m: the ray clears (30, 20) and marks (40, 20)
  ASSERT_TRUE(publishUntil(costmap, pub, 1.0f, 40, 20, kLethalObstacle));
  EXPECT_EQ(m.cost(30, 20), kFreeSpace);
  const std::vector<std::size_t> changed = costmap.takeChangedCells();
  EXPECT_EQ(changed, (std::vector<std::size_t>{20u * 60u + 30u, 20u * 60u + 40u}));

  // beyond obstacle_range (2.0 m): not marked, and the old obstacle is cleared
  ASSERT_TRUE(publishUntil(costmap, pub, 2.2f, 40, 20, kFreeSpace));
  EXPECT_EQ(m.cost(59, 20), kFreeSpace);  // cleared to the edge of the map

  // a cloud: (0, 0.5, 0) in the laser frame is (1.025, 1.525, 0.2) in the map, cell (20, 30);
  // (0.5, 0, 1.1) is at z = 1.3 m in the map, above max_obstacle_height (1.0 m): ignored
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(10.0);
  while (ros::WallTime::now() < end && m.cost(20, 30) != kLethalObstacle)
  {
    cloud_pub.publish(cloud({{0.0f, 0.5f, 0.0f}, {0.5f, 0.0f, 1.1f}}));
    ros::WallDuration(0.05).sleep();
    ros::spinOnce();
    costmap.updateMap(1.0, 1.0, 0.0);
  }
  EXPECT_EQ(m.cost(20, 30), kLethalObstacle);
  EXPECT_EQ(m.cost(30, 20), kFreeSpace);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "obstacle_test");
  return RUN_ALL_TESTS();
}
