// OMPL planner on the cost grid: collision-free 8-connected cell paths whose grid cost is never
// below the optimum (A*), cost-aware detours, status codes, config validation.
#include <gtest/gtest.h>

#include "e2map_planner/astar.hpp"
#include "e2map_planner/ompl_planner.hpp"
#include "test_dstar_maps.hpp"

using e2map::AStar;
using e2map::Cell;
using e2map::OmplPlanner;
using e2map::OmplPlannerConfig;
using e2map::PlannerConfig;
using e2map::PlanResult;
using e2map::PlanStatus;
using e2map::costmap::Costmap2D;
using e2map::test::at;
namespace costmap = e2map::costmap;
using e2map::test::uniformGrid;
using e2map::test::validPath;

namespace
{
// 60 x 40 map at 0.05 m with a wall at x = 30 (gap at y 30..34) and a few boxes.
Costmap2D wallMap()
{
  Costmap2D g = uniformGrid(60, 40, 0, 0.05);
  for (int y = 0; y < 40; ++y)
  {
    if (y < 30 || y > 34)
    {
      g.setCost(30, y, costmap::kLethalObstacle);
    }
  }
  for (int y = 10; y < 16; ++y)
  {
    for (int x = 10; x < 18; ++x)
    {
      g.setCost(x, y, costmap::kInscribedInflatedObstacle);
    }
  }
  return g;
}

OmplPlannerConfig fastConfig(const std::string& planner)
{
  OmplPlannerConfig c;
  c.planner = planner;
  c.time_limit_s = 0.25;
  c.seed = 1234;
  return c;
}
}  // namespace

class OmplPlannerTypes : public testing::TestWithParam<std::string>
{
};

TEST_P(OmplPlannerTypes, FindsValidPathNotCheaperThanGridOptimum)
{
  const Costmap2D g = wallMap();
  const Cell s{2, 2}, t{57, 5};
  OmplPlanner o;
  ASSERT_TRUE(o.setOmplConfig(fastConfig(GetParam())).ok());
  ASSERT_TRUE(o.setMap(g).ok());
  EXPECT_EQ(o.name(), "ompl_" + GetParam());
  const PlanResult r = o.plan(s, t);
  ASSERT_EQ(r.code, PlanStatus::kOk) << r.message;
  EXPECT_TRUE(validPath(g, PlannerConfig(), r.path, s, t));
  AStar a;
  ASSERT_TRUE(a.setMap(g).ok());
  const PlanResult best = a.plan(s, t);
  ASSERT_TRUE(best.ok());
  EXPECT_GE(r.cost_units, best.cost_units);
  EXPECT_EQ(e2map::GridCostModel(g, PlannerConfig()).pathUnits(r.path), r.cost_units);
  // Not absurd either: within 2x of the optimum through the single gap.
  EXPECT_LT(r.cost, 2.0 * best.cost);
  // The continuous path is collision-free and starts/ends at the cell centres.
  ASSERT_GE(o.lastWaypoints().size(), 2u);
  EXPECT_NEAR(o.lastWaypoints().front().first, 0.125, 1e-12);
  EXPECT_NEAR(o.lastWaypoints().back().second, 0.275, 1e-12);
  EXPECT_GT(o.lastContinuousCost(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Planners, OmplPlannerTypes,
                         testing::Values(std::string("rrtstar"), std::string("informed_rrtstar"),
                                         std::string("prmstar")));

TEST(OmplPlanner, AvoidsAHighCostBandWhenWeighted)
{
  // 40 x 40, a horizontal band of cost 252 across the middle with a free gap at the right.
  Costmap2D g = uniformGrid(40, 40, 0, 0.05);
  for (int y = 18; y < 22; ++y)
  {
    for (int x = 0; x < 32; ++x)
    {
      g.setCost(x, y, costmap::kMaxNonObstacle);
    }
  }
  OmplPlanner o;
  PlannerConfig pc;
  pc.cost_weight = 20.0;  // crossing 4 cells of the band costs like 4 * 21 free cells
  ASSERT_TRUE(o.setConfig(pc).ok());
  ASSERT_TRUE(o.setOmplConfig(fastConfig("rrtstar")).ok());
  ASSERT_TRUE(o.setMap(g).ok());
  const PlanResult r = o.plan({5, 5}, {5, 35});
  ASSERT_TRUE(r.ok()) << r.message;
  int band_cells = 0;
  for (const Cell& c : r.path)
  {
    band_cells += g.cost(c.x, c.y) == costmap::kMaxNonObstacle ? 1 : 0;
  }
  EXPECT_EQ(band_cells, 0);  // goes round through the gap
}

TEST(OmplPlanner, StatusCodes)
{
  Costmap2D g = uniformGrid(20, 20, 0, 0.05);
  for (int y = 0; y < 20; ++y)
  {
    g.setCost(10, y, costmap::kLethalObstacle);
  }
  g.setCost(1, 1, costmap::kLethalObstacle);
  OmplPlanner o;
  OmplPlannerConfig c = fastConfig("rrtstar");
  c.time_limit_s = 0.05;
  ASSERT_TRUE(o.setOmplConfig(c).ok());
  EXPECT_EQ(o.plan({0, 0}, {19, 19}).code, PlanStatus::kNoMap);
  ASSERT_TRUE(o.setMap(g).ok());
  EXPECT_EQ(o.plan({1, 1}, {19, 19}).code, PlanStatus::kStartBlocked);
  EXPECT_EQ(o.plan({0, 0}, {10, 5}).code, PlanStatus::kGoalBlocked);
  EXPECT_EQ(o.plan({0, 0}, {20, 5}).code, PlanStatus::kGoalOutOfMap);
  const PlanResult r = o.plan({0, 0}, {19, 19});
  EXPECT_EQ(r.code, PlanStatus::kNoPath);
  EXPECT_NE(r.message.find("no exact solution"), std::string::npos) << r.message;
  EXPECT_TRUE(r.path.empty());
  const PlanResult same = o.plan({0, 0}, {0, 0});
  ASSERT_TRUE(same.ok());
  EXPECT_EQ(same.path.size(), 1u);
}

TEST(OmplPlanner, RejectsBadConfig)
{
  OmplPlanner o;
  OmplPlannerConfig c;
  c.planner = "rrt_connect";
  EXPECT_EQ(o.setOmplConfig(c).code, PlanStatus::kInvalidInput);
  c = OmplPlannerConfig();
  c.time_limit_s = 0.0;
  EXPECT_EQ(o.setOmplConfig(c).code, PlanStatus::kInvalidInput);
  c = OmplPlannerConfig();
  c.goal_bias = 1.5;
  EXPECT_EQ(o.setOmplConfig(c).code, PlanStatus::kInvalidInput);
  EXPECT_EQ(o.omplConfig().planner, "rrtstar");  // unchanged
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
