// GridGeometry: world <-> cell conversions, windows.
#include <gtest/gtest.h>

#include <e2map_core/grid_geometry.hpp>

#include <cmath>
#include <limits>

using e2map::CellWindow;
using e2map::GridGeometry;

TEST(GridGeometry, WorldToCellAndBack)
{
  const GridGeometry g(0.05, -2.0, 1.0, 100, 40);
  EXPECT_EQ(g.validate(), "");
  EXPECT_EQ(g.size(), 4000u);
  int ix = -1, iy = -1;
  ASSERT_TRUE(g.worldToCell(-2.0, 1.0, ix, iy));
  EXPECT_EQ(ix, 0);
  EXPECT_EQ(iy, 0);
  ASSERT_TRUE(g.worldToCell(0.526, 2.999, ix, iy));
  EXPECT_EQ(ix, 50);  // (0.526 + 2) / 0.05 = 50.52
  EXPECT_EQ(iy, 39);  // (2.999 - 1) / 0.05 = 39.98
  EXPECT_FALSE(g.worldToCell(-2.001, 1.5, ix, iy));
  EXPECT_FALSE(g.worldToCell(0.0, 3.0, ix, iy));  // 40 cells * 0.05 = 2 m: y = 3.0 is the edge, outside
  EXPECT_FALSE(g.worldToCell(std::numeric_limits<double>::quiet_NaN(), 1.5, ix, iy));
  EXPECT_FALSE(g.worldToCell(0.0, std::numeric_limits<double>::infinity(), ix, iy));
  EXPECT_EQ(ix, 50);  // untouched on failure
  double wx = 0, wy = 0;
  g.cellToWorld(50, 39, wx, wy);
  EXPECT_DOUBLE_EQ(wx, 0.525);
  EXPECT_DOUBLE_EQ(wy, 2.975);
  EXPECT_EQ(g.index(50, 39), 39u * 100u + 50u);
  g.cellOf(3950, ix, iy);
  EXPECT_EQ(ix, 50);
  EXPECT_EQ(iy, 39);
  EXPECT_TRUE(g.isInside(99, 39));
  EXPECT_FALSE(g.isInside(100, 0));
  EXPECT_FALSE(g.isInside(0, -1));
}

TEST(GridGeometry, Validation)
{
  EXPECT_NE(GridGeometry(-0.05, 0, 0, 10, 10).validate(), "");
  EXPECT_NE(GridGeometry(0.0, 0, 0, 10, 10).validate(), "");
  EXPECT_NE(GridGeometry(std::nan(""), 0, 0, 10, 10).validate(), "");
  EXPECT_NE(GridGeometry(0.05, std::nan(""), 0, 10, 10).validate(), "");
  EXPECT_NE(GridGeometry(0.05, 0, 0, 0, 10).validate(), "");
  EXPECT_NE(GridGeometry(0.05, 0, 0, 100000, 100000).validate(), "");
}

TEST(CellWindow, MergeClipContains)
{
  const CellWindow a = CellWindow::fromSize(2, 3, 4, 5);
  const CellWindow b = CellWindow::fromSize(5, 1, 10, 2);
  EXPECT_EQ(a, (CellWindow{2, 3, 6, 8}));  // half-open [min, max)
  const CellWindow m = a.merged(b);
  EXPECT_EQ(m.min_x, 2);
  EXPECT_EQ(m.min_y, 1);
  EXPECT_EQ(m.max_x, 15);
  EXPECT_EQ(m.max_y, 8);
  EXPECT_TRUE(a.merged(CellWindow{}).min_x == 2 && a.merged(CellWindow{}).width() == 4);
  EXPECT_TRUE(CellWindow{}.merged(b).width() == 10);
  CellWindow in_place = a;
  in_place.merge(b);
  EXPECT_EQ(in_place, m);
  const CellWindow c = m.clipped(CellWindow::fromSize(0, 0, 10, 4));
  EXPECT_EQ(c.min_x, 2);
  EXPECT_EQ(c.min_y, 1);
  EXPECT_EQ(c.width(), 8);
  EXPECT_EQ(c.height(), 3);
  EXPECT_TRUE(a.clipped(CellWindow::fromSize(20, 20, 2, 2)).empty());
  EXPECT_TRUE(a.contains(5, 7));
  EXPECT_FALSE(a.contains(6, 7));
  EXPECT_FALSE(a.intersects(b));  // b ends at row 2, a starts at row 3
  EXPECT_TRUE(a.intersects(CellWindow::fromSize(5, 7, 10, 2)));
  EXPECT_FALSE(a.intersects(CellWindow::fromSize(6, 0, 1, 1)));
  EXPECT_EQ(a.area(), 20u);
  EXPECT_EQ(a.grown(1), (CellWindow{1, 2, 7, 9}));
  const GridGeometry g(0.05, 0, 0, 10, 10);
  const CellWindow k = g.clip(CellWindow::fromSize(-3, 8, 5, 5));
  EXPECT_EQ(k.min_x, 0);
  EXPECT_EQ(k.min_y, 8);
  EXPECT_EQ(k.width(), 2);
  EXPECT_EQ(k.height(), 2);
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
