// Compatibility suite, ROS-free part: the scenarios of costmap_2d's coordinates_test and of the
// string / padding part of its footprint_tests (ros-planning/navigation, costmap_2d/test),
// re-written on our classes. Each check asserts costmap_2d's value, or our documented value
// (e2map_core_ros/README.md, "Differences from costmap_2d") with the reason next to it.
// The layer scenarios (inflation, obstacle, static, footprint parameters) are in
// e2map_core_ros/test/costmap/rostest_costmap_2d_compat*.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "e2map_core/costmap/costmap_2d.hpp"
#include "e2map_core/costmap/footprint.hpp"

using namespace e2map::costmap;

// coordinates_test: easy_coordinates_test (2 x 3 cells of 1 m at the origin)
TEST(Costmap2dCompat, EasyCoordinates)
{
  const Costmap2D costmap(2, 3, 1.0, 0.0, 0.0);
  double wx = 0.0;
  double wy = 0.0;
  costmap.mapToWorld(0, 0, wx, wy);
  EXPECT_DOUBLE_EQ(wx, 0.5);
  EXPECT_DOUBLE_EQ(wy, 0.5);
  costmap.mapToWorld(1, 2, wx, wy);
  EXPECT_DOUBLE_EQ(wx, 1.5);
  EXPECT_DOUBLE_EQ(wy, 2.5);
  int mx = -1;
  int my = -1;
  ASSERT_TRUE(costmap.worldToMap(wx, wy, mx, my));
  EXPECT_EQ(mx, 1);
  EXPECT_EQ(my, 2);
  costmap.worldToMapNoBounds(wx, wy, mx, my);
  EXPECT_EQ(mx, 1);
  EXPECT_EQ(my, 2);
  wx = 2.5;
  EXPECT_FALSE(costmap.worldToMap(wx, wy, mx, my));
  costmap.worldToMapEnforceBounds(wx, wy, mx, my);
  EXPECT_EQ(mx, 1);
  EXPECT_EQ(my, 2);
  costmap.worldToMapNoBounds(wx, wy, mx, my);
  EXPECT_EQ(mx, 2);
  EXPECT_EQ(my, 2);
  const std::vector<std::pair<double, int>> column = {{0.0, 0}, {0.25, 0}, {0.75, 0}, {0.9999, 0},
                                                      {1.0, 1}, {1.25, 1}, {1.75, 1}, {1.9999, 1}};
  for (const auto& c : column)
  {
    ASSERT_TRUE(costmap.worldToMap(c.first, wy, mx, my)) << c.first;
    EXPECT_EQ(mx, c.second) << c.first;
  }
  EXPECT_FALSE(costmap.worldToMap(2.0, wy, mx, my));
  costmap.worldToMapEnforceBounds(2.0, wy, mx, my);
  EXPECT_EQ(mx, 1);
}

// coordinates_test: hard_coordinates_test (0.1 m cells, origin (-0.2, 0.2))
TEST(Costmap2dCompat, HardCoordinates)
{
  const Costmap2D costmap(2, 3, 0.1, -0.2, 0.2);
  double wx = 0.0;
  double wy = 0.0;
  costmap.mapToWorld(0, 0, wx, wy);
  EXPECT_DOUBLE_EQ(wx, -0.15);
  EXPECT_DOUBLE_EQ(wy, 0.25);
  costmap.mapToWorld(1, 2, wx, wy);
  EXPECT_DOUBLE_EQ(wx, -0.05);
  EXPECT_DOUBLE_EQ(wy, 0.45);
  int mx = -1;
  int my = -1;
  EXPECT_TRUE(costmap.worldToMap(wx, wy, mx, my));
  EXPECT_EQ(mx, 1);
  EXPECT_EQ(my, 2);
  costmap.worldToMapNoBounds(wx, wy, mx, my);
  EXPECT_EQ(mx, 1);
  EXPECT_EQ(my, 2);
  wx = 2.5;
  EXPECT_FALSE(costmap.worldToMap(wx, wy, mx, my));
  costmap.worldToMapEnforceBounds(wx, wy, mx, my);
  EXPECT_EQ(mx, 1);
  EXPECT_EQ(my, 2);
  costmap.worldToMapNoBounds(wx, wy, mx, my);
  EXPECT_EQ(mx, 27);
  EXPECT_EQ(my, 2);
}

// Documented difference "negative cell coordinates": costmap_2d's worldToMapNoBounds truncates
// toward zero, so a point half a cell left of the origin lands in cell 0 (inside the grid);
// we floor, giving cell -1, the cell that really holds the point (a ray from outside the grid
// then starts outside it instead of on the border cell).
TEST(Costmap2dCompat, NegativeCoordinatesAreFloored)
{
  const Costmap2D costmap(2, 3, 1.0, 0.0, 0.0);
  int mx = 0;
  int my = 0;
  costmap.worldToMapNoBounds(-0.5, -0.5, mx, my);
  EXPECT_EQ(mx, -1);  // costmap_2d: 0
  EXPECT_EQ(my, -1);  // costmap_2d: 0
}

// footprint_tests: unpadded_footprint_from_string_param
TEST(Costmap2dCompat, FootprintFromString)
{
  std::vector<FootprintPoint> fp;
  std::string error;
  ASSERT_TRUE(parseFootprintString("[[1, 1], [-1, 1], [-1, -1]]", fp, error)) << error;
  ASSERT_EQ(fp.size(), 3u);
  EXPECT_DOUBLE_EQ(fp[0].x, 1.0);
  EXPECT_DOUBLE_EQ(fp[0].y, 1.0);
  EXPECT_DOUBLE_EQ(fp[1].x, -1.0);
  EXPECT_DOUBLE_EQ(fp[1].y, 1.0);
  EXPECT_DOUBLE_EQ(fp[2].x, -1.0);
  EXPECT_DOUBLE_EQ(fp[2].y, -1.0);
  EXPECT_TRUE(validateFootprint(fp, error)) << error;
}

// footprint_tests: padded_footprint_from_string_param (footprint_padding 0.5)
TEST(Costmap2dCompat, PaddedFootprintFromString)
{
  std::vector<FootprintPoint> fp;
  std::string error;
  ASSERT_TRUE(parseFootprintString("[[1, 1], [-1, 1], [-1, -1]]", fp, error)) << error;
  const std::vector<FootprintPoint> padded = padFootprint(fp, 0.5);
  ASSERT_EQ(padded.size(), 3u);
  EXPECT_DOUBLE_EQ(padded[0].x, 1.5);
  EXPECT_DOUBLE_EQ(padded[0].y, 1.5);
  EXPECT_DOUBLE_EQ(padded[1].x, -1.5);
  EXPECT_DOUBLE_EQ(padded[1].y, 1.5);
  EXPECT_DOUBLE_EQ(padded[2].x, -1.5);
  EXPECT_DOUBLE_EQ(padded[2].y, -1.5);
}

// footprint_tests: radius_param (robot_radius 10). Documented difference "circular footprint":
// costmap_2d puts the 16 corners on the circle, the first at (10, 0), so the polygon's
// inscribed radius is 10 cos(pi / 16) = 9.81 m and the inflation layer's inscribed cells are
// smaller than the robot; ours pushes the corners out to 10 / cos(pi / 16), starting at angle
// pi / 16, so the inscribed radius is exactly robot_radius.
TEST(Costmap2dCompat, CircleFootprint)
{
  const std::vector<FootprintPoint> fp = makeCircleFootprint(10.0);
  ASSERT_EQ(fp.size(), 16u);                     // as costmap_2d
  EXPECT_NEAR(inscribedRadius(fp), 10.0, 1e-9);  // costmap_2d: 9.808
  const double corner = 10.0 / std::cos(M_PI / 16.0);
  EXPECT_NEAR(fp[0].x, corner * std::cos(M_PI / 16.0), 1e-9);  // costmap_2d: 10
  EXPECT_NEAR(fp[0].y, corner * std::sin(M_PI / 16.0), 1e-9);  // costmap_2d: 0
}

// footprint_tests: footprint_from_same_level_param ("[[1, 2], [3, 4], [5, 6]]"). Documented
// difference "degenerate footprint": costmap_2d takes the three collinear points as a footprint
// (zero area, inscribed radius 0); we refuse it with the reason, as any footprint that is not a
// polygon.
TEST(Costmap2dCompat, CollinearFootprintIsRefused)
{
  std::vector<FootprintPoint> fp;
  std::string error;
  ASSERT_TRUE(parseFootprintString("[[1, 2], [3, 4], [5, 6]]", fp, error)) << error;
  ASSERT_EQ(fp.size(), 3u);  // parsed as costmap_2d
  EXPECT_FALSE(validateFootprint(fp, error));
  EXPECT_NE(error.find("no area"), std::string::npos) << error;
}

// footprint_tests: footprint_from_xmlrpc_param_failure, in the string form (a 3-value point):
// costmap_2d throws, we return the reason.
TEST(Costmap2dCompat, ThreeValuePointIsRefused)
{
  std::vector<FootprintPoint> fp;
  std::string error;
  EXPECT_FALSE(parseFootprintString("[[0.1, 0.1], [-0.1, 0.1, 77.0], [-0.1, -0.1], [0.1, -0.1]]", fp, error));
  EXPECT_FALSE(error.empty());
  EXPECT_TRUE(fp.empty());
}
