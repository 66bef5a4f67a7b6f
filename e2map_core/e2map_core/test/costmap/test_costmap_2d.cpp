// ROS-free gtests of the grid class (geometry, conversions, windows).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "e2map_core/costmap/costmap_2d.hpp"

using e2map::CellWindow;
using e2map::costmap::Bounds;
using e2map::costmap::Costmap2D;

TEST(Costmap2D, GeometryAndIndexing)
{
  Costmap2D m(40, 30, 0.05, -1.0, 2.0, 7);
  EXPECT_EQ(m.sizeX(), 40);
  EXPECT_EQ(m.sizeY(), 30);
  EXPECT_DOUBLE_EQ(m.sizeInMetersX(), 2.0);
  EXPECT_DOUBLE_EQ(m.sizeInMetersY(), 1.5);
  EXPECT_EQ(m.cells().size(), 1200u);
  EXPECT_EQ(m.cost(39, 29), 7);
  EXPECT_EQ(m.index(3, 2), 83u);
  int ix = 0;
  int iy = 0;
  m.indexToCells(83, ix, iy);
  EXPECT_EQ(ix, 3);
  EXPECT_EQ(iy, 2);
  m.setCost(3, 2, 200);
  EXPECT_EQ(m.data()[83], 200);
}

TEST(Costmap2D, WorldToMapAndBack)
{
  Costmap2D m(40, 30, 0.05, -1.0, 2.0);
  int ix = -5;
  int iy = -5;
  ASSERT_TRUE(m.worldToMap(-1.0, 2.0, ix, iy));
  EXPECT_EQ(ix, 0);
  EXPECT_EQ(iy, 0);
  ASSERT_TRUE(m.worldToMap(-0.874, 2.126, ix, iy));  // 2.52 cells, 2.52 cells
  EXPECT_EQ(ix, 2);
  EXPECT_EQ(iy, 2);
  double wx = 0.0;
  double wy = 0.0;
  m.mapToWorld(2, 2, wx, wy);
  EXPECT_NEAR(wx, -0.875, 1e-12);
  EXPECT_NEAR(wy, 2.125, 1e-12);
  // outside or not finite: false, outputs untouched
  ix = 99;
  iy = 99;
  EXPECT_FALSE(m.worldToMap(1.0, 2.5, ix, iy));  // x = 1.0 is one past the last column
  EXPECT_FALSE(m.worldToMap(-1.01, 2.5, ix, iy));
  EXPECT_FALSE(m.worldToMap(std::nan(""), 2.5, ix, iy));
  EXPECT_EQ(ix, 99);
  EXPECT_EQ(iy, 99);
  m.worldToMapNoBounds(-1.07, 1.93, ix, iy);
  EXPECT_EQ(ix, -2);
  EXPECT_EQ(iy, -2);
  m.worldToMapEnforceBounds(5.0, -3.0, ix, iy);
  EXPECT_EQ(ix, 39);
  EXPECT_EQ(iy, 0);
}

TEST(Costmap2D, BoundsToWindowIsExactOnCellEdges)
{
  Costmap2D m(100, 80, 0.05, 0.0, 0.0);
  // the world box of window [10, 25) x [7, 13) maps back to exactly that window
  const CellWindow w{10, 7, 25, 13};
  const Bounds b = m.windowToBounds(w);
  EXPECT_NEAR(b.min_x, 0.5, 1e-12);
  EXPECT_NEAR(b.max_y, 0.65, 1e-12);
  EXPECT_EQ(m.boundsToWindow(b), w);
  // every window of a sweep maps back exactly despite 0.05 not being exact in binary
  for (int x0 = 0; x0 < 100; x0 += 7)
  {
    for (int x1 = x0 + 1; x1 <= 100; x1 += 11)
    {
      const CellWindow v{x0, x0 % 80, x1, std::min(80, x0 % 80 + 3)};
      EXPECT_EQ(m.boundsToWindow(m.windowToBounds(v)), v) << x0 << " " << x1;
    }
  }
  // a box inside one cell touches that cell; a point on an edge touches one cell
  Bounds p;
  p.expand(0.512, 0.333);
  EXPECT_EQ(m.boundsToWindow(p), (CellWindow{10, 6, 11, 7}));
  Bounds q;
  q.expand(0.5, 0.5);
  EXPECT_EQ(m.boundsToWindow(q), (CellWindow{10, 10, 11, 11}));
  // clipping, empty and infinite boxes
  Bounds big;
  big.expand(-3.0, -3.0);
  big.expand(0.1, 10.0);
  EXPECT_EQ(m.boundsToWindow(big), (CellWindow{0, 0, 2, 80}));
  EXPECT_TRUE(m.boundsToWindow(Bounds()).empty());
  EXPECT_EQ(m.boundsToWindow(Bounds::infinite()), m.fullWindow());
}

TEST(Costmap2D, WindowOperations)
{
  Costmap2D a(10, 10, 0.1, 0.0, 0.0, 0);
  a.resetWindow(CellWindow{2, 3, 5, 4}, 9);
  int count = 0;
  for (int y = 0; y < 10; ++y)
  {
    for (int x = 0; x < 10; ++x)
    {
      count += a.cost(x, y) == 9 ? 1 : 0;
    }
  }
  EXPECT_EQ(count, 3);
  EXPECT_EQ(a.cost(4, 3), 9);
  EXPECT_EQ(a.cost(5, 3), 0);
  // clipped reset
  a.resetWindow(CellWindow{8, 8, 20, 20}, 1);
  EXPECT_EQ(a.cost(9, 9), 1);
  EXPECT_EQ(a.cost(7, 9), 0);

  Costmap2D b(10, 10, 0.1, 0.0, 0.0, 50);
  ASSERT_TRUE(a.copyWindowFrom(b, CellWindow{0, 0, 2, 2}));
  EXPECT_EQ(a.cost(1, 1), 50);
  EXPECT_EQ(a.cost(2, 1), 0);
  Costmap2D c(5, 5, 0.1, 0.0, 0.0, 50);
  EXPECT_FALSE(a.copyWindowFrom(c, CellWindow{0, 0, 2, 2}));

  CellWindow w{1, 1, 3, 3};
  w.merge(CellWindow{5, 0, 6, 2});
  EXPECT_EQ(w, (CellWindow{1, 0, 6, 3}));
  w.merge(CellWindow{});
  EXPECT_EQ(w, (CellWindow{1, 0, 6, 3}));
  EXPECT_EQ(w.grown(2).clipped(CellWindow{0, 0, 7, 4}), (CellWindow{0, 0, 7, 4}));
  EXPECT_EQ(w.area(), 15u);
  EXPECT_EQ(a.cellDistance(0.55), 6);
  EXPECT_EQ(a.cellDistance(0.5), 5);
  EXPECT_EQ(a.cellDistance(-1.0), 0);
}

TEST(Costmap2D, ResizeRejectsBadResolution)
{
  Costmap2D m(4, 4, 0.05, 0.0, 0.0);
  m.resize(6, 2, std::numeric_limits<double>::quiet_NaN(), 1.0, 1.0);
  EXPECT_EQ(m.sizeX(), 6);
  EXPECT_DOUBLE_EQ(m.resolution(), 0.05);
  m.resize(-3, 2, 0.1, 1.0, 1.0);
  EXPECT_EQ(m.sizeX(), 0);
  EXPECT_TRUE(m.cells().empty());
}
