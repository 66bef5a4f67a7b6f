// ROS-free gtests of the value conversions (emotion / occupancy -> cost) and of the
// map_server file reader.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <unistd.h>

#include "e2map_core/costmap/cost_conversion.hpp"
#include "e2map_core/costmap/map_file.hpp"

using namespace e2map::costmap;

TEST(CostConversion, EmotionRule)
{
  // round(c * 252 / 99 * weight), capped at 252; 100 lethal; -1 unknown
  EXPECT_EQ(emotionToCost(0, 1.0), 0);
  EXPECT_EQ(emotionToCost(1, 1.0), 3);
  EXPECT_EQ(emotionToCost(33, 1.0), 84);
  EXPECT_EQ(emotionToCost(50, 1.0), 127);
  EXPECT_EQ(emotionToCost(99, 1.0), 252);
  EXPECT_EQ(emotionToCost(50, 0.5), 64);
  EXPECT_EQ(emotionToCost(99, 0.5), 126);
  EXPECT_EQ(emotionToCost(10, 1.5), 38);
  EXPECT_EQ(emotionToCost(60, 2.0), 252);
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
  EXPECT_EQ(occupancyToCost(50, false, false), 126);  // round(50 / 100 * 252)
  EXPECT_EQ(occupancyToCost(65, false, false, 65), kLethalObstacle);
}

namespace
{
std::string tmpDir()
{
  char pattern[] = "/tmp/e2map_costmap_test_XXXXXX";
  const char* d = mkdtemp(pattern);
  return d != nullptr ? std::string(d) : std::string("/tmp");
}

void writeFile(const std::string& path, const std::string& text)
{
  std::ofstream f(path, std::ios::binary);
  f << text;
}
}  // namespace

TEST(MapFile, ReadsTrinaryMapBottomRowFirst)
{
  const std::string dir = tmpDir();
  // 3 x 2 binary PGM: top row  0 (black), 254 (white), 205 (grey)
  //                   bottom row 254, 254, 0
  std::string pgm = "P5\n3 2\n255\n";
  const unsigned char px[] = { 0, 254, 205, 254, 254, 0 };
  pgm.append(reinterpret_cast<const char*>(px), sizeof(px));
  writeFile(dir + "/m.pgm", pgm);
  writeFile(dir + "/m.yaml", "image: m.pgm\nresolution: 0.1\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\n"
                             "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  OccupancyData map;
  std::string error;
  ASSERT_TRUE(loadMapServerFile(dir + "/m.yaml", map, error)) << error;
  EXPECT_EQ(map.width, 3);
  EXPECT_EQ(map.height, 2);
  EXPECT_DOUBLE_EQ(map.resolution, 0.1);
  EXPECT_DOUBLE_EQ(map.origin_x, -1.0);
  EXPECT_DOUBLE_EQ(map.origin_y, 2.0);
  ASSERT_EQ(map.data.size(), 6u);
  // row iy = 0 is the bottom image row
  EXPECT_EQ(map.data[0], 0);
  EXPECT_EQ(map.data[1], 0);
  EXPECT_EQ(map.data[2], 100);
  EXPECT_EQ(map.data[3], 100);
  EXPECT_EQ(map.data[4], 0);
  EXPECT_EQ(map.data[5], -1);

  // negate flips black and white
  writeFile(dir + "/n.yaml", "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 1\n");
  ASSERT_TRUE(loadMapServerFile(dir + "/n.yaml", map, error)) << error;
  EXPECT_EQ(map.data[2], 0);    // black pixel: free
  EXPECT_EQ(map.data[4], 100);  // white pixel: occupied
  EXPECT_EQ(map.data[5], 100);  // grey 205: p = 205 / 255 = 0.80 > 0.65
}

TEST(MapFile, ErrorsLeaveTheOutputUntouched)
{
  const std::string dir = tmpDir();
  OccupancyData map;
  map.width = 7;
  std::string error;
  EXPECT_FALSE(loadMapServerFile(dir + "/missing.yaml", map, error));
  EXPECT_NE(error.find("missing.yaml"), std::string::npos);
  writeFile(dir + "/a.yaml", "image: none.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  EXPECT_FALSE(loadMapServerFile(dir + "/a.yaml", map, error));
  EXPECT_NE(error.find("none.pgm"), std::string::npos);
  writeFile(dir + "/b.yaml", "image: none.pgm\nresolution: -0.1\norigin: [0, 0, 0]\n");
  EXPECT_FALSE(loadMapServerFile(dir + "/b.yaml", map, error));
  writeFile(dir + "/c.yaml", "image: none.pgm\nresolution: 0.1\norigin: [0, 0]\n");
  EXPECT_FALSE(loadMapServerFile(dir + "/c.yaml", map, error));
  writeFile(dir + "/d.yaml", "image: none.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nfree_thresh: 0.9\n");
  EXPECT_FALSE(loadMapServerFile(dir + "/d.yaml", map, error));
  writeFile(dir + "/e.yaml", "resolution: [\n");
  EXPECT_FALSE(loadMapServerFile(dir + "/e.yaml", map, error));
  EXPECT_EQ(map.width, 7);
}

TEST(MapFile, ReadsTheSampleRoom)
{
  OccupancyData map;
  std::string error;
  ASSERT_TRUE(loadMapServerFile(std::string(E2MAP_REPO_DIR) + "/config/maps/room/room.yaml", map, error)) << error;
  EXPECT_EQ(map.width, 160);
  EXPECT_EQ(map.height, 160);
  EXPECT_DOUBLE_EQ(map.resolution, 0.05);
  // the room has an outer wall: the corner cell is occupied
  EXPECT_EQ(map.data[0], 100);
}
