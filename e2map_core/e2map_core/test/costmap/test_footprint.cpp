// ROS-free gtests of the footprint helpers: bad polygons, the string form, padding, the cells a
// footprint covers; and of the rolling window, the combination methods and the voxel columns.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "e2map_core/costmap/footprint.hpp"
#include "e2map_core/costmap/grid_layer.hpp"
#include "e2map_core/costmap/layered_costmap.hpp"
#include "e2map_core/costmap/voxel_grid.hpp"

using e2map::CellWindow;
using namespace e2map::costmap;

TEST(Footprint, BadPolygonsAreRefusedWithTheReason)
{
  std::string error;
  EXPECT_FALSE(validateFootprint({{0.1, 0.1}, {-0.1, 0.1}}, error));
  EXPECT_NE(error.find("at least 3 points, got 2"), std::string::npos) << error;
  EXPECT_FALSE(validateFootprint({{0.1, 0.1}, {std::nan(""), 0.1}, {-0.1, -0.1}}, error));
  EXPECT_NE(error.find("not finite"), std::string::npos) << error;
  // a bow tie: the edges (0,0)-(2,2) and (2,0)-(0,1) cross
  EXPECT_FALSE(validateFootprint({{0, 0}, {2, 2}, {2, 0}, {0, 1}}, error));
  EXPECT_NE(error.find("intersects itself"), std::string::npos) << error;
  EXPECT_TRUE(validateFootprint({{1, 1}, {-1, 1}, {-1, -1}, {1, -1}}, error)) << error;
}

TEST(Footprint, MalformedStringsAreRefused)
{
  std::vector<FootprintPoint> fp;
  std::string error;
  for (const std::string text : {"", "[[1, 1], [-1, 1], [-1, -1]", "[[1, 1] [-1, 1]]", "[[1, a], [2, 2], [3, 1]]",
                                 "[[1, 1], [-1, 1], [-1, -1]] x", "1, 1, 2", "[[1, nan], [0, 1], [1, 0]]"})
  {
    EXPECT_FALSE(parseFootprintString(text, fp, error)) << text;
    EXPECT_FALSE(error.empty()) << text;
  }
  EXPECT_TRUE(parseFootprintString(" [ [0.3,0.2],[-0.3, 0.2] , [-0.3,-0.2], [0.3,-2e-1] ] ", fp, error)) << error;
  ASSERT_EQ(fp.size(), 4u);
  EXPECT_DOUBLE_EQ(fp[3].y, -0.2);
}

TEST(Footprint, PaddingKeepsZeroCoordinates)
{
  const std::vector<FootprintPoint> padded = padFootprint({{0.5, 0.0}, {0.0, 0.5}, {-0.5, -0.5}}, 0.1);
  EXPECT_DOUBLE_EQ(padded[0].x, 0.6);
  EXPECT_DOUBLE_EQ(padded[0].y, 0.0);
  EXPECT_DOUBLE_EQ(padded[1].y, 0.6);
  EXPECT_DOUBLE_EQ(padded[2].x, -0.6);
}

TEST(Footprint, PolygonCellsOfASquareAtAPose)
{
  const Costmap2D grid(20, 20, 0.1, 0.0, 0.0);
  // a 0.4 m square turned by 90 degrees around (1.0, 1.0): cells 8..11 (0.8 .. 1.2 m) on both axes,
  // the corners on cell edges landing in the upper cells, so 8..12 = 5 x 5
  const auto cells = polygonCells(
      grid, transformFootprint(1.0, 1.0, M_PI / 2.0, {{0.2, 0.2}, {-0.2, 0.2}, {-0.2, -0.2}, {0.2, -0.2}}));
  int min_x = 100;
  int max_x = -1;
  for (const auto& c : cells)
  {
    min_x = std::min(min_x, c.first);
    max_x = std::max(max_x, c.first);
  }
  EXPECT_GE(cells.size(), 16u);
  EXPECT_LE(cells.size(), 25u);
  EXPECT_GE(min_x, 7);
  EXPECT_LE(max_x, 12);
  // clipped to the grid near the border
  EXPECT_TRUE(std::all_of(cells.begin(), cells.end(), [&](const auto& c) { return grid.inside(c.first, c.second); }));
}

namespace
{
// A layer holding a fixed grid, combined with a given method (for the combination rules).
class FixedLayer : public GridLayer
{
public:
  FixedLayer(CombinationMethod method, std::uint8_t value) : method_(method), value_(value) {}
  void updateBounds(double, double, double, Bounds& bounds) override { touchWindow(grid_.fullWindow(), bounds); }
  void updateCosts(Costmap2D& master, const CellWindow& window) override { combine(master, window, method_); }
  void matchSize() override
  {
    GridLayer::matchSize();
    std::fill(grid_.data(), grid_.data() + grid_.cells().size(), value_);
  }

private:
  CombinationMethod method_;
  std::uint8_t value_;
};

std::uint8_t combined(CombinationMethod second, std::uint8_t first_value, std::uint8_t second_value)
{
  LayeredCostmap costmap("map", false);
  auto a = std::make_shared<FixedLayer>(CombinationMethod::kTrueOverwrite, first_value);
  auto b = std::make_shared<FixedLayer>(second, second_value);
  costmap.addLayer(a);
  a->initialize(&costmap, "a", "", nullptr);
  costmap.addLayer(b);
  b->initialize(&costmap, "b", "", nullptr);
  costmap.resizeMap(2, 2, 1.0, 0.0, 0.0);
  costmap.updateMap(0.0, 0.0, 0.0);
  return costmap.costmap().cost(0, 0);
}
}  // namespace

TEST(CombinationMethod, ParameterValuesAndRules)
{
  CombinationMethod m = CombinationMethod::kMaximum;
  std::string error;
  ASSERT_TRUE(combinationFromParameter(99, m, error));
  EXPECT_EQ(m, CombinationMethod::kNothing);
  ASSERT_TRUE(combinationFromParameter(2, m, error));
  EXPECT_EQ(m, CombinationMethod::kAddition);
  EXPECT_FALSE(combinationFromParameter(5, m, error));
  EXPECT_NE(error.find("got 5"), std::string::npos);
  EXPECT_EQ(combined(CombinationMethod::kOverwrite, 200, 10), 10);
  EXPECT_EQ(combined(CombinationMethod::kMaximum, 200, 10), 200);
  EXPECT_EQ(combined(CombinationMethod::kAddition, 200, 10), 210);
  EXPECT_EQ(combined(CombinationMethod::kAddition, 200, 100), kMaxNonObstacle);  // capped below inscribed
  EXPECT_EQ(combined(CombinationMethod::kAddition, kNoInformation, 7), 7);
  EXPECT_EQ(combined(CombinationMethod::kNothing, 200, 10), 200);
}

TEST(RollingWindow, TheMasterFollowsTheRobotAndKeepsTheOverlap)
{
  LayeredCostmap costmap("odom", false);
  costmap.setRollingWindow(true);
  costmap.resizeMap(40, 40, 0.1, 0.0, 0.0);
  costmap.updateMap(0.0, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(costmap.costmap().originX(), -2.0);
  EXPECT_DOUBLE_EQ(costmap.costmap().originY(), -2.0);
  bool resized = false;
  costmap.takeChangedCells(&resized);
  EXPECT_TRUE(resized);                                           // a move is a geometry change for the planners
  costmap.costmap().setCost(25, 20, 77);                          // world (0.55, 0.05)
  const UpdateReport report = costmap.updateMap(1.03, 0.0, 0.0);  // 10 cells (1.03 m truncated) right
  EXPECT_TRUE(report.resized);
  EXPECT_NEAR(costmap.costmap().originX(), -1.0, 1e-9);
  EXPECT_EQ(costmap.costmap().costAt(0.55, 0.05), 0);  // redrawn: no layer keeps it
}

TEST(Costmap2D, UpdateOriginKeepsTheOverlap)
{
  Costmap2D m(10, 10, 1.0, 0.0, 0.0, kNoInformation);
  m.setCost(5, 5, 100);
  m.updateOrigin(2.7, -1.2);  // whole cells, truncated toward zero: +2, -1
  EXPECT_DOUBLE_EQ(m.originX(), 2.0);
  EXPECT_DOUBLE_EQ(m.originY(), -1.0);
  EXPECT_EQ(m.cost(3, 6), 100);  // the same world cell (5.5, 5.5)
  EXPECT_EQ(m.cost(9, 9), kNoInformation);
  // a layer following a master moved by whole cells lands exactly on the master's origin
  Costmap2D master(40, 40, 0.05, -1.0, -0.5);
  Costmap2D layer = master;
  master.updateOrigin(-0.9, -0.5);  // 2 cells, 0.1 / 0.05 = 1.9999999999999996 in double
  layer.updateOrigin(master.originX(), master.originY());
  EXPECT_TRUE(layer.sameGeometry(master));
  EXPECT_NEAR(master.originX(), -0.9, 1e-12);
}

TEST(VoxelGrid, ColumnsAreMarkedClearedAndProjected)
{
  VoxelGrid voxels;
  VoxelConfig config;  // costmap_2d's defaults: 10 voxels of 0.2 m, unknown_threshold 15, mark_threshold 0
  std::string error;
  ASSERT_TRUE(voxels.configure(config, error)) << error;
  config.z_voxels = 17;
  EXPECT_FALSE(VoxelGrid().configure(config, error));
  const Costmap2D grid(20, 20, 0.1, 0.0, 0.0);
  Observation o;
  o.origin = Point3{0.05, 1.05, 0.5};
  o.points = {Point3{1.55, 1.05, 0.5}, Point3{1.05, 1.55, 2.5}};  // the second above the top voxel (2.0 m)
  o.obstacle_range = 5.0;
  o.raytrace_range = 5.0;
  o.max_obstacle_height = 3.0;
  std::vector<std::pair<int, int>> changed;
  voxels.apply(grid, {&o}, changed);
  EXPECT_FALSE(changed.empty());
  EXPECT_EQ(voxels.columnCost(15, 10), kLethalObstacle);  // the end point's voxel (z 0.4..0.6) is marked
  EXPECT_EQ(voxels.marked(15, 10), 1u << 2);
  EXPECT_EQ(voxels.columnCost(8, 10), kFreeSpace);   // 1 known, 9 unknown <= 15: free (costmap_2d's default)
  EXPECT_EQ(voxels.columnCost(10, 15), kFreeSpace);  // a point above the grid marks nothing
  // a stricter unknown_threshold keeps a column with one known voxel unknown
  config.z_voxels = 10;
  config.unknown_threshold = 8;
  ASSERT_TRUE(voxels.configure(config, error));
  changed.clear();
  voxels.apply(grid, {&o}, changed);
  EXPECT_EQ(voxels.columnCost(8, 10), kNoInformation);
  // a later ray through the marked voxel clears it
  Observation through = o;
  through.points = {Point3{1.95, 1.05, 0.5}};
  changed.clear();
  voxels.apply(grid, {&through}, changed);
  EXPECT_EQ(voxels.marked(15, 10), 0u);
  EXPECT_EQ(voxels.columnCost(19, 10), kLethalObstacle);
}
