// Round trips of the ROS converters (e2map_core_ros/conversions.hpp).
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "e2map_core_ros/conversions.hpp"

namespace rc = e2map::ros_conversions;
using e2map::CellWindow;
using e2map::GridGeometry;

namespace
{
std::vector<int8_t> randomCost(std::size_t n, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> d(-1, 100);
  std::vector<int8_t> c(n);
  for (auto& v : c)
  {
    v = static_cast<int8_t>(d(rng));
  }
  return c;
}

std_msgs::Header header()
{
  std_msgs::Header h;
  h.frame_id = "map";
  h.stamp = ros::Time(12, 345);
  return h;
}
}  // namespace

TEST(RosConversions, MapMetaDataRoundTrip)
{
  const GridGeometry g(0.05, -1.25, 2.5, 37, 21);
  const nav_msgs::MapMetaData info = rc::toMapMetaData(g, ros::Time(7, 0));
  EXPECT_FLOAT_EQ(info.resolution, 0.05f);
  EXPECT_EQ(info.width, 37u);
  EXPECT_EQ(info.height, 21u);
  EXPECT_DOUBLE_EQ(info.origin.position.x, -1.25);
  EXPECT_DOUBLE_EQ(info.origin.position.y, 2.5);
  EXPECT_DOUBLE_EQ(info.origin.orientation.w, 1.0);
  EXPECT_EQ(info.map_load_time, ros::Time(7, 0));

  GridGeometry back;
  ASSERT_EQ(rc::fromMapMetaData(info, back), "");
  EXPECT_EQ(back.width(), 37);
  EXPECT_EQ(back.height(), 21);
  EXPECT_DOUBLE_EQ(back.originX(), -1.25);
  EXPECT_DOUBLE_EQ(back.originY(), 2.5);
  // resolution goes through float32 in the message
  EXPECT_DOUBLE_EQ(back.resolution(), static_cast<double>(0.05f));
}

TEST(RosConversions, MapMetaDataRefusesRotatedOrBrokenInfo)
{
  const GridGeometry g(0.1, 0.0, 0.0, 4, 3);
  GridGeometry out(0.2, 1.0, 1.0, 2, 2);
  nav_msgs::MapMetaData rotated = rc::toMapMetaData(g);
  rotated.origin.orientation.z = std::sin(0.25);
  rotated.origin.orientation.w = std::cos(0.25);
  EXPECT_NE(rc::fromMapMetaData(rotated, out).find("rotated"), std::string::npos);

  nav_msgs::MapMetaData nan_res = rc::toMapMetaData(g);
  nan_res.resolution = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(rc::fromMapMetaData(nan_res, out), "");

  nav_msgs::MapMetaData zero = rc::toMapMetaData(g);
  zero.width = 0;
  EXPECT_NE(rc::fromMapMetaData(zero, out), "");
  // untouched on failure
  EXPECT_EQ(out, GridGeometry(0.2, 1.0, 1.0, 2, 2));
}

TEST(RosConversions, OccupancyGridKeepsRowMajorOrder)
{
  const GridGeometry g(0.05, 0.0, 0.0, 5, 4);
  const std::vector<int8_t> cost = randomCost(g.size(), 1);
  const nav_msgs::OccupancyGrid grid = rc::toOccupancyGrid(g, cost, header());
  EXPECT_EQ(grid.header.frame_id, "map");
  EXPECT_EQ(grid.info.width, 5u);
  EXPECT_EQ(grid.info.height, 4u);
  ASSERT_EQ(grid.data.size(), 20u);
  // cell (ix=3, iy=2) is data[2 * 5 + 3]
  EXPECT_EQ(grid.data[13], cost[g.index(3, 2)]);
  EXPECT_EQ(std::vector<int8_t>(grid.data.begin(), grid.data.end()), cost);
  EXPECT_THROW(rc::toOccupancyGrid(g, std::vector<int8_t>(19, 0), header()), std::invalid_argument);
}

TEST(RosConversions, UpdateWindowRoundTrip)
{
  const GridGeometry g(0.05, 0.0, 0.0, 30, 20);
  const std::vector<int8_t> before = randomCost(g.size(), 2);
  std::vector<int8_t> after = before;
  const CellWindow w = CellWindow::fromSize(7, 4, 9, 6);
  for (int iy = w.min_y; iy < w.max_y; ++iy)
  {
    for (int ix = w.min_x; ix < w.max_x; ++ix)
    {
      after[g.index(ix, iy)] = static_cast<int8_t>((ix * 7 + iy * 3) % 100);
    }
  }
  const map_msgs::OccupancyGridUpdate up = rc::toOccupancyGridUpdate(g, after, w, header());
  EXPECT_EQ(up.x, 7);
  EXPECT_EQ(up.y, 4);
  EXPECT_EQ(up.width, 9u);
  EXPECT_EQ(up.height, 6u);
  ASSERT_EQ(up.data.size(), 54u);
  // first value: cell (7, 4); last: cell (15, 9)
  EXPECT_EQ(up.data.front(), static_cast<int8_t>((7 * 7 + 4 * 3) % 100));
  EXPECT_EQ(up.data.back(), static_cast<int8_t>((15 * 7 + 9 * 3) % 100));

  nav_msgs::OccupancyGrid grid = rc::toOccupancyGrid(g, before, header());
  ASSERT_EQ(rc::applyOccupancyGridUpdate(up, grid), "");
  EXPECT_EQ(std::vector<int8_t>(grid.data.begin(), grid.data.end()), after);
}

TEST(RosConversions, UpdateWindowIsClippedToTheGrid)
{
  const GridGeometry g(0.05, 0.0, 0.0, 10, 8);
  const std::vector<int8_t> cost = randomCost(g.size(), 3);
  const map_msgs::OccupancyGridUpdate up =
      rc::toOccupancyGridUpdate(g, cost, CellWindow::fromSize(-3, 6, 5, 10), header());
  EXPECT_EQ(up.x, 0);
  EXPECT_EQ(up.y, 6);
  EXPECT_EQ(up.width, 2u);
  EXPECT_EQ(up.height, 2u);
  ASSERT_EQ(up.data.size(), 4u);
  EXPECT_EQ(up.data[3], cost[g.index(1, 7)]);

  const map_msgs::OccupancyGridUpdate none =
      rc::toOccupancyGridUpdate(g, cost, CellWindow::fromSize(20, 20, 3, 3), header());
  EXPECT_EQ(none.width, 0u);
  EXPECT_EQ(none.height, 0u);
  EXPECT_TRUE(none.data.empty());
}

TEST(RosConversions, ApplyUpdateRefusesBadWindows)
{
  const GridGeometry g(0.05, 0.0, 0.0, 10, 8);
  const std::vector<int8_t> cost = randomCost(g.size(), 4);
  nav_msgs::OccupancyGrid grid = rc::toOccupancyGrid(g, cost, header());
  map_msgs::OccupancyGridUpdate up;
  up.x = 8;
  up.y = 0;
  up.width = 3;  // 8 + 3 > 10
  up.height = 1;
  up.data.assign(3, 5);
  EXPECT_NE(rc::applyOccupancyGridUpdate(up, grid).find("outside"), std::string::npos);
  up.x = 0;
  up.data.assign(2, 5);  // 2 values for 3 cells
  EXPECT_NE(rc::applyOccupancyGridUpdate(up, grid), "");
  EXPECT_EQ(std::vector<int8_t>(grid.data.begin(), grid.data.end()), cost);
}

TEST(RosConversions, EmotionGridRoundTrip)
{
  const GridGeometry g(0.05, 1.0, -2.0, 6, 3);
  std::vector<float> field(g.size());
  for (std::size_t i = 0; i < field.size(); ++i)
  {
    field[i] = 0.125f * static_cast<float>(i);
  }
  const e2map_msgs::EmotionGrid msg = rc::toEmotionGrid(g, field, 2.5f, header());
  EXPECT_FLOAT_EQ(msg.max_value, 2.5f);
  EXPECT_EQ(msg.info.width, 6u);
  EXPECT_EQ(msg.header.frame_id, "map");

  GridGeometry g2;
  std::vector<float> f2;
  ASSERT_EQ(rc::fromEmotionGrid(msg, g2, f2), "");
  EXPECT_EQ(f2, field);
  EXPECT_EQ(g2.width(), 6);
  EXPECT_EQ(g2.height(), 3);
  EXPECT_DOUBLE_EQ(g2.originY(), -2.0);

  e2map_msgs::EmotionGrid bad = msg;
  bad.data[4] = std::numeric_limits<float>::infinity();
  EXPECT_NE(rc::fromEmotionGrid(bad, g2, f2).find("index 4"), std::string::npos);
  bad = msg;
  bad.data.pop_back();
  EXPECT_NE(rc::fromEmotionGrid(bad, g2, f2), "");
  EXPECT_EQ(f2, field);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
