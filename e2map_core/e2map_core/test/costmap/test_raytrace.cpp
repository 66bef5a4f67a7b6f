// ROS-free gtests of Bresenham ray tracing and of marking / clearing an obstacle grid.
#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "e2map_core/costmap/raytrace.hpp"

using namespace e2map::costmap;
using e2map::CellWindow;

TEST(Raytrace, BresenhamCells)
{
  std::vector<std::pair<int, int>> cells;
  bresenhamLine(0, 0, 5, 2, [&](int x, int y) {
    cells.emplace_back(x, y);
    return true;
  });
  const std::vector<std::pair<int, int>> expected{{0, 0}, {1, 0}, {2, 1}, {3, 1}, {4, 2}, {5, 2}};
  EXPECT_EQ(cells, expected);
  cells.clear();
  bresenhamLine(3, 3, 3, -1, [&](int x, int y) {
    cells.emplace_back(x, y);
    return y > 1;  // stop after (3, 1)
  });
  EXPECT_EQ(cells, (std::vector<std::pair<int, int>>{{3, 3}, {3, 2}, {3, 1}}));
}

TEST(Raytrace, MarkAndClear)
{
  Costmap2D grid(40, 40, 0.1, 0.0, 0.0, kNoInformation);
  Observation o;
  o.origin = Point3{0.55, 0.55, 0.3};
  o.points = {Point3{2.05, 0.55, 0.3}};  // 1.5 m ahead along +x
  Bounds touched;
  applyObservation(grid, o, touched);
  EXPECT_EQ(grid.cost(20, 5), kLethalObstacle);
  for (int x = 5; x < 20; ++x)
  {
    EXPECT_EQ(grid.cost(x, 5), kFreeSpace) << x;
  }
  EXPECT_EQ(grid.cost(21, 5), kNoInformation);
  EXPECT_EQ(grid.cost(10, 6), kNoInformation);
  EXPECT_EQ(grid.boundsToWindow(touched), (CellWindow{5, 5, 21, 6}));

  // the obstacle moved away: a longer ray clears it and marks the new end
  Observation o2 = o;
  o2.points = {Point3{2.55, 0.55, 0.3}};
  Bounds touched2;
  applyObservation(grid, o2, touched2);
  EXPECT_EQ(grid.cost(20, 5), kFreeSpace);
  EXPECT_EQ(grid.cost(25, 5), kLethalObstacle);
  EXPECT_EQ(grid.boundsToWindow(touched2), (CellWindow{20, 5, 26, 6}));  // only what changed

  // out of obstacle range: cleared up to raytrace range, not marked
  Observation far = o;
  far.obstacle_range = 1.0;
  far.raytrace_range = 1.2;
  far.points = {Point3{0.55, 3.05, 0.3}};  // 2.5 m along +y
  Bounds touched3;
  applyObservation(grid, far, touched3);
  EXPECT_EQ(grid.cost(5, 17), kFreeSpace);      // 1.2 m
  EXPECT_EQ(grid.cost(5, 18), kNoInformation);  // beyond raytrace range
  EXPECT_EQ(grid.cost(5, 30), kNoInformation);  // the point itself is not marked

  // height band and non-finite points
  Observation high = o;
  high.clearing = false;
  high.points = {Point3{1.05, 2.05, 5.0}, Point3{std::nan(""), 1.0, 0.3}};
  Bounds touched4;
  applyObservation(grid, high, touched4);
  EXPECT_TRUE(touched4.empty());
}

TEST(Raytrace, FreeRaysClearWithoutMarking)
{
  Costmap2D grid(20, 20, 0.1, 0.0, 0.0, kNoInformation);
  grid.setCost(8, 2, kLethalObstacle);
  Observation o;
  o.origin = Point3{0.25, 0.25, 0.0};
  o.free_rays = {Point3{1.25, 0.25, 0.0}};
  Bounds touched;
  applyObservation(grid, o, touched);
  EXPECT_EQ(grid.cost(8, 2), kFreeSpace);
  EXPECT_EQ(grid.cost(12, 2), kFreeSpace);  // end cell cleared too
  EXPECT_EQ(grid.cost(13, 2), kNoInformation);
}
