// ROS-free gtests of the value conversions (emotion / occupancy -> cost). The map_server
// file reader the static layer uses is tested with the core library (test/test_map_io.cpp).
#include <gtest/gtest.h>

#include <cmath>

#include "e2map_core/costmap/cost_conversion.hpp"

using namespace e2map::costmap;

TEST(CostConversion, EmotionRule)
{
  // round(c * 252 / 99 * weight), capped at 252; 100 lethal; -1 unknown
  EXPECT_EQ(emotionToCost(0, 1.0), 0);
  EXPECT_EQ(emotionToCost(1, 1.0), 3);
  EXPECT_EQ(emotionToCost(33, 1.0), 84);
  EXPECT_EQ(emotionToCost(50, 1.0), 127);
  EXPECT_EQ(emotionToCost(99, 1.0), kMaxNonObstacle);
  EXPECT_EQ(emotionToCost(50, 0.5), 64);
  EXPECT_EQ(emotionToCost(99, 0.5), 126);
  EXPECT_EQ(emotionToCost(10, 1.5), 38);
  EXPECT_EQ(emotionToCost(60, 2.0), kMaxNonObstacle);
  EXPECT_EQ(emotionToCost(100, 0.0), kLethalObstacle);
  EXPECT_EQ(emotionToCost(-1, 1.0), kNoInformation);
  EXPECT_EQ(emotionToCost(-1, 1.0, kFreeSpace), kFreeSpace);
  EXPECT_EQ(emotionToCost(50, -3.0), 0);
  EXPECT_EQ(emotionToCost(50, std::nan("")), 0);
}

TEST(CostConversion, OccupancyRule)
{
  EXPECT_EQ(occupancyToCost(-1, true, true), kNoInformation);
  EXPECT_EQ(occupancyToCost(-1, false, true), kFreeSpace);
  EXPECT_EQ(occupancyToCost(100, false, true), kLethalObstacle);
  EXPECT_EQ(occupancyToCost(0, false, true), kFreeSpace);
  EXPECT_EQ(occupancyToCost(50, false, true), kFreeSpace);
  EXPECT_EQ(occupancyToCost(50, false, false), 127);                  // floor(50 / 100 * 254), costmap_2d's scale
  EXPECT_EQ(occupancyToCost(-2, true, true), kLethalObstacle);        // byte 254 >= threshold
  EXPECT_EQ(occupancyToCost(0, true, true, 100, 0), kNoInformation);  // unknown_cost_value 0
  EXPECT_EQ(occupancyToCost(-1, true, true, 100, 0), kLethalObstacle);
  EXPECT_EQ(occupancyToCost(65, false, false, 65), kLethalObstacle);
}
