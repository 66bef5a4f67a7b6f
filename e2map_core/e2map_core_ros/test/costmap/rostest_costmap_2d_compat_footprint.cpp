// Compatibility suite, footprint parameters: the scenarios of costmap_2d's footprint_tests
// (parameters in costmap_2d_compat.test, as in its footprint_tests.launch) on LayeredCostmapROS,
// and the bad footprints that must be refused with the parameter and its value.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <ros/ros.h>

#include "e2map_core_ros/costmap/layered_costmap_ros.hpp"

using namespace e2map::costmap;

namespace
{
std::vector<FootprintPoint> footprintOf(const std::string& ns)
{
  LayeredCostmapROS costmap(ros::NodeHandle("~" + ns), nullptr);
  return costmap.footprint();
}

// The message of the exception a costmap in `ns` throws ("" when none).
std::string errorOf(const std::string& ns)
{
  try
  {
    LayeredCostmapROS costmap(ros::NodeHandle("~" + ns), nullptr);
  }
  catch (const std::invalid_argument& e)
  {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(FootprintCompat, unpadded_footprint_from_string_param)
{
  const auto fp = footprintOf("unpadded/string");  // footprint found one level up (searchParam)
  ASSERT_EQ(fp.size(), 3u);
  EXPECT_DOUBLE_EQ(fp[0].x, 1.0);
  EXPECT_DOUBLE_EQ(fp[0].y, 1.0);
  EXPECT_DOUBLE_EQ(fp[1].x, -1.0);
  EXPECT_DOUBLE_EQ(fp[1].y, 1.0);
  EXPECT_DOUBLE_EQ(fp[2].x, -1.0);
  EXPECT_DOUBLE_EQ(fp[2].y, -1.0);
}

TEST(FootprintCompat, padded_footprint_from_string_param)
{
  const auto fp = footprintOf("padded/string");
  ASSERT_EQ(fp.size(), 3u);
  EXPECT_DOUBLE_EQ(fp[0].x, 1.5);
  EXPECT_DOUBLE_EQ(fp[0].y, 1.5);
  EXPECT_DOUBLE_EQ(fp[1].x, -1.5);
  EXPECT_DOUBLE_EQ(fp[1].y, 1.5);
  EXPECT_DOUBLE_EQ(fp[2].x, -1.5);
  EXPECT_DOUBLE_EQ(fp[2].y, -1.5);
}

// Documented difference "circular footprint": 16 corners as costmap_2d, pushed out so that the
// inscribed radius is robot_radius (costmap_2d: first corner (10, 0), inscribed 9.81 m).
TEST(FootprintCompat, radius_param)
{
  LayeredCostmapROS costmap(ros::NodeHandle("~radius/sub"), nullptr);
  ASSERT_EQ(costmap.footprint().size(), 16u);
  EXPECT_NEAR(costmap.inscribedRadius(), 10.0, 1e-9);
  EXPECT_NEAR(costmap.circumscribedRadius(), 10.0 / std::cos(M_PI / 16.0), 1e-9);
}

TEST(FootprintCompat, footprint_from_xmlrpc_param)
{
  const auto fp = footprintOf("xmlrpc");
  ASSERT_EQ(fp.size(), 4u);
  const double expected[4][2] = {{0.1, 0.1}, {-0.1, 0.1}, {-0.1, -0.1}, {0.1, -0.1}};
  for (int i = 0; i < 4; ++i)
  {
    EXPECT_DOUBLE_EQ(fp[i].x, expected[i][0]);
    EXPECT_DOUBLE_EQ(fp[i].y, expected[i][1]);
  }
}

// Documented difference "degenerate footprint": costmap_2d takes [[1, 2], [3, 4], [5, 6]]
// (three points on a line); we refuse it, naming the parameter and the value.
TEST(FootprintCompat, footprint_from_same_level_param)
{
  const std::string error = errorOf("same_level");
  EXPECT_NE(error.find("same_level/footprint"), std::string::npos) << error;
  EXPECT_NE(error.find("[[1, 2], [3, 4], [5, 6]]"), std::string::npos) << error;
  EXPECT_NE(error.find("no area"), std::string::npos) << error;
}

TEST(FootprintCompat, footprint_from_xmlrpc_param_failure)
{
  const std::string error = errorOf("xmlrpc_fail");  // costmap_2d throws too
  EXPECT_NE(error.find("xmlrpc_fail/footprint"), std::string::npos) << error;
  EXPECT_NE(error.find("point 1"), std::string::npos) << error;
}

// Documented difference "defaults": no footprint parameter at all gives our robot_radius 0.18 m
// and footprint_padding 0 (the E2Map robot); costmap_2d: robot_radius 0.46 + padding 0.01.
TEST(FootprintCompat, footprint_empty)
{
  LayeredCostmapROS costmap(ros::NodeHandle("~empty"), nullptr);
  ASSERT_EQ(costmap.footprint().size(), 16u);
  EXPECT_NEAR(costmap.inscribedRadius(), 0.18, 1e-9);
  EXPECT_DOUBLE_EQ(costmap.footprintPadding(), 0.0);
}

// ---- bad input: a clear error naming the parameter and the value, never a fallback ----

TEST(FootprintErrors, BadFootprintsNameTheParameterAndTheValue)
{
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"bad_two_points", "at least 3 points"}, {"bad_nan", "not finite"},
      {"bad_bow_tie", "intersects itself"},    {"bad_string", "expected a list of [x, y] pairs"},
      {"bad_padding", "footprint_padding"},    {"bad_radius", "robot_radius"}};
  for (const auto& c : cases)
  {
    const std::string error = errorOf(c.first);
    EXPECT_NE(error.find(c.first + "/"), std::string::npos) << c.first << ": " << error;
    EXPECT_NE(error.find(c.second), std::string::npos) << c.first << ": " << error;
  }
  // the value itself is in the message
  EXPECT_NE(errorOf("bad_string").find("\"[[0.2, 0.2], [-0.2, 0.2], [-0.2 -0.2]]\""), std::string::npos)
      << errorOf("bad_string");
}

TEST(FootprintErrors, FootprintTopicRefusesAPolygonThatIsNotOne)
{
  LayeredCostmapROS costmap(ros::NodeHandle("~xmlrpc"), nullptr);
  std::string error;
  EXPECT_FALSE(costmap.setUnpaddedFootprint({{0.1, 0.1}, {-0.1, 0.1}}, error));
  EXPECT_FALSE(error.empty());
  EXPECT_EQ(costmap.footprint().size(), 4u);  // unchanged
  EXPECT_TRUE(costmap.setUnpaddedFootprint({{0.3, 0.0}, {-0.1, 0.2}, {-0.1, -0.2}}, error)) << error;
  EXPECT_EQ(costmap.footprint().size(), 3u);
}
