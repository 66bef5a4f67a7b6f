// ROS-free gtests of the inflation rule: exact costs at given distances and the
// incremental update (window + radius) equal to a full recomputation.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "e2map_core/costmap/inflation.hpp"

using namespace e2map::costmap;
using e2map::CellWindow;

namespace
{
Inflator makeInflator(double res = 0.05)
{
  Inflator inf;
  InflationConfig c;
  c.inflation_radius = 0.55;
  c.cost_scaling_factor = 10.0;
  c.inscribed_radius = 0.18;
  std::string error;
  EXPECT_TRUE(inf.configure(c, res, error)) << error;
  return inf;
}
}  // namespace

TEST(Inflation, CostAtDistance)
{
  const Inflator inf = makeInflator();
  EXPECT_EQ(inf.cellRadius(), 11);
  EXPECT_EQ(inf.costAtDistance(0.0), kLethalObstacle);
  EXPECT_EQ(inf.costAtDistance(0.05), kInscribedInflatedObstacle);
  EXPECT_EQ(inf.costAtDistance(0.18), kInscribedInflatedObstacle);
  // floor(252 * exp(-10 * (d - 0.18)))
  EXPECT_EQ(inf.costAtDistance(0.20), 206);
  EXPECT_EQ(inf.costAtDistance(0.25), 125);
  EXPECT_EQ(inf.costAtDistance(0.50), 10);
  EXPECT_EQ(inf.costAtDistance(0.55), 6);
  EXPECT_EQ(inf.costAtDistance(0.5501), 0);
  EXPECT_EQ(inf.costAtDistance(-1.0), 0);
}

TEST(Inflation, RejectsBadConfigAndKeepsOld)
{
  Inflator inf = makeInflator();
  InflationConfig bad;
  bad.inflation_radius = -1.0;
  std::string error;
  EXPECT_FALSE(inf.configure(bad, 0.05, error));
  EXPECT_FALSE(error.empty());
  EXPECT_DOUBLE_EQ(inf.config().inflation_radius, 0.55);
  bad = InflationConfig();
  EXPECT_FALSE(inf.configure(bad, 0.0, error));
  bad.cost_scaling_factor = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(inf.configure(bad, 0.05, error));
  EXPECT_EQ(inf.cellRadius(), 11);
}

TEST(Inflation, SingleObstacleCosts)
{
  Inflator inf = makeInflator();
  Costmap2D m(41, 41, 0.05, 0.0, 0.0);
  m.setCost(20, 20, kLethalObstacle);
  inf.inflate(m, m.fullWindow());
  EXPECT_EQ(m.cost(20, 20), kLethalObstacle);
  EXPECT_EQ(m.cost(21, 20), kInscribedInflatedObstacle);
  EXPECT_EQ(m.cost(23, 20), kInscribedInflatedObstacle);  // 0.15 m
  EXPECT_EQ(m.cost(24, 20), 206);                         // 0.20 m
  EXPECT_EQ(m.cost(20, 25), 125);                         // 0.25 m
  EXPECT_EQ(m.cost(23, 23), 182);                         // 0.2121 m
  EXPECT_EQ(m.cost(22, 24), 162);                         // 0.2236 m
  EXPECT_EQ(m.cost(10, 20), 10);                          // 0.50 m
  EXPECT_EQ(m.cost(20, 9), 6);                            // 0.55 m
  EXPECT_EQ(m.cost(20, 8), 0);                            // 0.60 m
  EXPECT_EQ(m.cost(28, 28), 0);                           // 0.566 m
}

TEST(Inflation, UnknownCellsOnlyTakeInscribedOrLethal)
{
  Inflator inf = makeInflator();
  Costmap2D m(30, 30, 0.05, 0.0, 0.0);
  m.setCost(10, 10, kLethalObstacle);
  m.setCost(12, 10, kNoInformation);  // 0.10 m: inscribed wins over unknown
  m.setCost(15, 10, kNoInformation);  // 0.25 m: stays unknown
  m.setCost(16, 10, 200);             // 0.30 m: inflation gives 75, the higher 200 stays
  inf.inflate(m, m.fullWindow());
  EXPECT_EQ(m.cost(12, 10), kInscribedInflatedObstacle);
  EXPECT_EQ(m.cost(15, 10), kNoInformation);
  EXPECT_EQ(m.cost(16, 10), 200);
}

TEST(Inflation, WindowUpdateEqualsFullRecomputation)
{
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> coin(0, 99);
  Costmap2D base(80, 60, 0.05, 0.0, 0.0);
  for (int y = 0; y < 60; ++y)
  {
    for (int x = 0; x < 80; ++x)
    {
      base.setCost(x, y, coin(rng) < 4 ? kLethalObstacle : kFreeSpace);
    }
  }
  Inflator inf = makeInflator();
  Costmap2D full = base;
  inf.inflate(full, full.fullWindow());

  // change lethal cells inside a window, then redo only that window grown by the radius
  Costmap2D changed = base;
  const CellWindow w{30, 20, 38, 26};
  for (int y = w.min_y; y < w.max_y; ++y)
  {
    for (int x = w.min_x; x < w.max_x; ++x)
    {
      changed.setCost(x, y, (x + y) % 5 == 0 ? kLethalObstacle : kFreeSpace);
    }
  }
  Costmap2D reference = changed;
  inf.inflate(reference, reference.fullWindow());

  Costmap2D incremental = full;  // inflated old map
  const CellWindow dirty = w.grown(inf.cellRadius()).clipped(CellWindow{0, 0, 80, 60});
  // the layered costmap resets the dirty window and redraws the layers below inflation
  for (int y = dirty.min_y; y < dirty.max_y; ++y)
  {
    for (int x = dirty.min_x; x < dirty.max_x; ++x)
    {
      incremental.setCost(x, y, changed.cost(x, y));
    }
  }
  inf.inflate(incremental, dirty);
  int differences = 0;
  for (std::size_t i = 0; i < reference.cells().size(); ++i)
  {
    differences += reference.cells()[i] != incremental.cells()[i] ? 1 : 0;
  }
  EXPECT_EQ(differences, 0);
  // and cells outside the grown window were not touched
  EXPECT_EQ(incremental.cost(0, 0), full.cost(0, 0));
}

TEST(Inflation, InscribedLargerThanInflationRadius)
{
  Inflator inf;
  InflationConfig c;
  c.inflation_radius = 0.1;
  c.inscribed_radius = 0.2;
  std::string error;
  ASSERT_TRUE(inf.configure(c, 0.05, error));
  EXPECT_EQ(inf.cellRadius(), 4);
  Costmap2D m(20, 20, 0.05, 0.0, 0.0);
  m.setCost(5, 5, kLethalObstacle);
  inf.inflate(m, m.fullWindow());
  EXPECT_EQ(m.cost(9, 5), kInscribedInflatedObstacle);  // 0.20 m
  EXPECT_EQ(m.cost(10, 5), 0);
}

TEST(Inflation, ReachIsCeilOfRadiusInCellsAsCostmap2d)
{
  // 0.55 m on a 0.10 m grid: costmap_2d inflates ceil(5.5) = 6 cells, so a cell 0.60 m away
  // gets floor(252 * exp(-10 * (0.60 - 0.18))) = 3, and 0.70 m nothing
  Inflator inf = makeInflator(0.10);
  EXPECT_EQ(inf.cellRadius(), 6);
  Costmap2D m(21, 21, 0.10, 0.0, 0.0);
  m.setCost(10, 10, kLethalObstacle);
  inf.inflate(m, m.fullWindow());
  EXPECT_EQ(m.cost(16, 10), 3);  // 0.60 m
  EXPECT_EQ(m.cost(17, 10), 0);  // 0.70 m
  EXPECT_EQ(m.cost(14, 14), 5);  // 0.566 m: 5.66 cells <= 6
  EXPECT_EQ(m.cost(15, 14), 0);  // 0.640 m: 6.4 cells > 6
}

TEST(Inflation, InflateUnknownLetsUnknownCellsTakeAnyCost)
{
  InflationConfig c;
  c.inflation_radius = 0.55;
  c.inscribed_radius = 0.18;
  c.inflate_unknown = true;
  Inflator inf;
  std::string error;
  ASSERT_TRUE(inf.configure(c, 0.05, error)) << error;
  Costmap2D m(30, 30, 0.05, 0.0, 0.0, kNoInformation);
  m.setCost(10, 10, kLethalObstacle);
  inf.inflate(m, m.fullWindow());
  EXPECT_EQ(m.cost(14, 10), 206);             // 0.20 m: graded cost written over unknown
  EXPECT_EQ(m.cost(25, 10), kNoInformation);  // 0.75 m: out of reach, still unknown
}
