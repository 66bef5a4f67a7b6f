// A* reference planner and the shared GridPlanner API: exact costs on hand-computed maps,
// status codes, corner cutting, unknown cells, input validation.
#include <gtest/gtest.h>

#include <cmath>

#include "e2map_planner/astar.hpp"
#include "test_dstar_maps.hpp"

using e2map::AStar;
using e2map::Cell;
using e2map::CellUpdate;
using e2map::CostGrid;
using e2map::GridCostModel;
using e2map::PlannerConfig;
using e2map::PlanResult;
using e2map::PlanStatus;
using e2map::test::uniformGrid;
using e2map::test::validPath;

namespace
{
const double kSqrt2 = 1.4142;  // diagonal step in the integer cost metric (14142 units)

PlanResult planOn(const CostGrid& g, Cell s, Cell t, const PlannerConfig& c = PlannerConfig())
{
  AStar a;
  EXPECT_TRUE(a.setConfig(c).ok());
  EXPECT_TRUE(a.setMap(g).ok());
  return a.plan(s, t);
}
}  // namespace

TEST(AStar, StraightCorridorCostIsLength)
{
  const CostGrid g = uniformGrid(5, 1, 0, 0.05);
  const PlanResult r = planOn(g, {0, 0}, {4, 0});
  ASSERT_EQ(r.status, PlanStatus::OK) << r.message;
  EXPECT_NEAR(r.cost, 4 * 0.05, 1e-12);
  ASSERT_EQ(r.path.size(), 5u);
  EXPECT_EQ(r.path.front(), (Cell{0, 0}));
  EXPECT_EQ(r.path.back(), (Cell{4, 0}));
}

TEST(AStar, DiagonalCostIsSqrt2PerStep)
{
  const CostGrid g = uniformGrid(3, 3, 0, 0.05);
  const PlanResult r = planOn(g, {0, 0}, {2, 2});
  ASSERT_EQ(r.status, PlanStatus::OK);
  EXPECT_NEAR(r.cost, 2 * kSqrt2 * 0.05, 1e-12);
  EXPECT_EQ(r.path.size(), 3u);
}

TEST(AStar, CellCostIsAdditiveWithWeight)
{
  // 3 x 1 corridor, middle cost 126: each edge costs 1 * (1 + (0 + 126/252) / 2) = 1.25.
  CostGrid g = uniformGrid(3, 1);
  g.costs[1] = 126;
  EXPECT_NEAR(planOn(g, {0, 0}, {2, 0}).cost, 2.5, 1e-12);
  PlannerConfig c;
  c.cost_weight = 3.0;  // 1 + 3 * 0.5 / 2 = 1.75 per edge
  EXPECT_NEAR(planOn(g, {0, 0}, {2, 0}, c).cost, 3.5, 1e-12);
  c.cost_weight = 0.0;  // pure length
  EXPECT_NEAR(planOn(g, {0, 0}, {2, 0}, c).cost, 2.0, 1e-12);
}

TEST(AStar, DetoursAroundACostlyCellWhenCheaper)
{
  // Row 0: 0 252 0; row 1 free. Through (1,0): 2 * (1 + 0.5) = 3. Via (1,1): 2 * sqrt2 = 2.83.
  CostGrid g = uniformGrid(3, 2);
  g.costs[1] = 252;
  const PlanResult r = planOn(g, {0, 0}, {2, 0});
  ASSERT_EQ(r.status, PlanStatus::OK);
  EXPECT_NEAR(r.cost, 2 * kSqrt2, 1e-12);
  ASSERT_EQ(r.path.size(), 3u);
  EXPECT_EQ(r.path[1], (Cell{1, 1}));
  // With weight 0.5 the straight line costs 2 * 1.25 = 2.5 < 2.83.
  PlannerConfig c;
  c.cost_weight = 0.5;
  const PlanResult r2 = planOn(g, {0, 0}, {2, 0}, c);
  EXPECT_NEAR(r2.cost, 2.5, 1e-12);
  EXPECT_EQ(r2.path[1], (Cell{1, 0}));
}

TEST(AStar, NeverCrossesLethalOrInscribedCells)
{
  // 7 x 5 map, wall at x = 3 with a single gap at y = 4.
  CostGrid g = uniformGrid(7, 5);
  for (int y = 0; y < 4; ++y)
  {
    g.costs[static_cast<std::size_t>(g.index(3, y))] = (y % 2) ? CostGrid::LETHAL : CostGrid::INSCRIBED;
  }
  const PlanResult r = planOn(g, {0, 0}, {6, 0});
  ASSERT_EQ(r.status, PlanStatus::OK);
  for (const Cell& c : r.path)
  {
    EXPECT_LT(g.costs[static_cast<std::size_t>(g.index(c))], 253);
  }
  EXPECT_TRUE(validPath(g, PlannerConfig(), r.path, {0, 0}, {6, 0}));
  // Shortest: (0,0) -> 3 diagonals to (3,3)? No: (3,3) is blocked, the gap is (3,4):
  // (0,0)->(1,1)->(2,2)->(2,3)? Corner rule forbids (2,3)->(3,4) because (3,3) is blocked, so
  // (2,3)->(2,4)->(3,4)->(4,4)->(4,3)->(5,2)->(6,1)->(6,0):
  // diagonals (0,0)->(1,1)->(2,2), (4,3)->(5,2)->(6,1); straight (2,2)->(2,3)->(2,4)->(3,4)->(4,4)->(4,3), (6,1)->(6,0)
  EXPECT_NEAR(r.cost, 4 * kSqrt2 + 6.0, 1e-12);
  // lethal_cost 254 makes INSCRIBED cells passable (weighing like 252).
  PlannerConfig c;
  c.lethal_cost = 254;
  const PlanResult r2 = planOn(g, {0, 0}, {6, 0}, c);
  ASSERT_EQ(r2.status, PlanStatus::OK);
  EXPECT_LT(r2.cost, r.cost);
}

TEST(AStar, NoCornerCutting)
{
  CostGrid g = uniformGrid(2, 2);
  g.costs[1] = CostGrid::LETHAL;  // (1, 0)
  const PlanResult r = planOn(g, {0, 0}, {1, 1});
  ASSERT_EQ(r.status, PlanStatus::OK);
  EXPECT_NEAR(r.cost, 2.0, 1e-12);  // via (0, 1), not the diagonal
  ASSERT_EQ(r.path.size(), 3u);
  EXPECT_EQ(r.path[1], (Cell{0, 1}));
  g.costs[2] = CostGrid::LETHAL;  // (0, 1) too: the diagonal squeeze is forbidden
  const PlanResult r2 = planOn(g, {0, 0}, {1, 1});
  EXPECT_EQ(r2.status, PlanStatus::NO_PATH);
  EXPECT_FALSE(r2.message.empty());
  EXPECT_TRUE(r2.path.empty());
}

TEST(AStar, UnreachableGoalGivesNoPathWithMessage)
{
  CostGrid g = uniformGrid(9, 9);
  for (int i = 0; i < 9; ++i)
  {
    g.costs[static_cast<std::size_t>(g.index(4, i))] = CostGrid::LETHAL;
  }
  const PlanResult r = planOn(g, {0, 0}, {8, 8});
  EXPECT_EQ(r.status, PlanStatus::NO_PATH);
  EXPECT_EQ(r.message, "goal unreachable from start");
  EXPECT_TRUE(r.path.empty());
}

TEST(AStar, StatusCodesForBadStartAndGoal)
{
  CostGrid g = uniformGrid(4, 4);
  g.costs[static_cast<std::size_t>(g.index(1, 1))] = CostGrid::LETHAL;
  g.costs[static_cast<std::size_t>(g.index(2, 2))] = CostGrid::NO_INFORMATION;
  AStar a;
  EXPECT_EQ(a.plan({0, 0}, {3, 3}).status, PlanStatus::NO_MAP);
  ASSERT_TRUE(a.setMap(g).ok());
  EXPECT_EQ(a.plan({1, 1}, {3, 3}).status, PlanStatus::START_BLOCKED);
  EXPECT_EQ(a.plan({0, 0}, {1, 1}).status, PlanStatus::GOAL_BLOCKED);
  EXPECT_EQ(a.plan({0, 0}, {2, 2}).status, PlanStatus::GOAL_BLOCKED);  // unknown
  EXPECT_EQ(a.plan({-1, 0}, {3, 3}).status, PlanStatus::START_OUT_OF_MAP);
  EXPECT_EQ(a.plan({0, 0}, {3, 4}).status, PlanStatus::GOAL_OUT_OF_MAP);
  const PlanResult r = a.plan({1, 1}, {3, 3});
  EXPECT_EQ(r.message, "start (1, 1) is blocked (cost 254)");
  EXPECT_STREQ(e2map::toString(PlanStatus::START_BLOCKED), "START_BLOCKED");
  const PlanResult same = a.plan({0, 0}, {0, 0});
  ASSERT_EQ(same.status, PlanStatus::OK);
  EXPECT_EQ(same.path.size(), 1u);
  EXPECT_EQ(same.cost, 0.0);
}

TEST(AStar, AllowUnknown)
{
  // A column of unknown cells separates start and goal.
  CostGrid g = uniformGrid(5, 3);
  for (int y = 0; y < 3; ++y)
  {
    g.costs[static_cast<std::size_t>(g.index(2, y))] = CostGrid::NO_INFORMATION;
  }
  EXPECT_EQ(planOn(g, {0, 1}, {4, 1}).status, PlanStatus::NO_PATH);
  PlannerConfig c;
  c.allow_unknown = true;
  const PlanResult r = planOn(g, {0, 1}, {4, 1}, c);
  ASSERT_EQ(r.status, PlanStatus::OK);
  EXPECT_NEAR(r.cost, 4.0, 1e-12);  // unknown_cost 0
  c.unknown_cost = 252;  // crossing the column costs 2 * 1.5 instead of 2
  EXPECT_NEAR(planOn(g, {0, 1}, {4, 1}, c).cost, 5.0, 1e-12);
}

TEST(AStar, RejectsBadConfigAndMapWithoutChange)
{
  AStar a;
  PlannerConfig c;
  c.cost_weight = std::nan("");
  EXPECT_EQ(a.setConfig(c).code, PlanStatus::INVALID_INPUT);
  c = PlannerConfig();
  c.lethal_cost = 0;
  EXPECT_EQ(a.setConfig(c).code, PlanStatus::INVALID_INPUT);
  c = PlannerConfig();
  c.unknown_cost = 253;
  EXPECT_EQ(a.setConfig(c).code, PlanStatus::INVALID_INPUT);
  EXPECT_EQ(a.config().cost_weight, 1.0);  // unchanged

  CostGrid g = uniformGrid(4, 4);
  ASSERT_TRUE(a.setMap(g).ok());
  CostGrid bad = g;
  bad.costs.pop_back();
  const e2map::Status st = a.setMap(bad);
  EXPECT_EQ(st.code, PlanStatus::INVALID_INPUT);
  EXPECT_NE(st.message.find("costs has 15 values"), std::string::npos) << st.message;
  bad = g;
  bad.resolution = -1.0;
  EXPECT_EQ(a.setMap(bad).code, PlanStatus::INVALID_INPUT);
  EXPECT_EQ(a.grid().costs.size(), 16u);
  EXPECT_EQ(a.plan({0, 0}, {3, 3}).status, PlanStatus::OK);
}

TEST(AStar, UpdatesChangeTheMapAndAreValidated)
{
  AStar a;
  ASSERT_TRUE(a.setMap(uniformGrid(5, 1)).ok());
  EXPECT_EQ(a.updateCells({CellUpdate{5, 0}}).code, PlanStatus::INVALID_INPUT);
  EXPECT_EQ(a.updateCells({CellUpdate{-1, 0}}).code, PlanStatus::INVALID_INPUT);
  ASSERT_TRUE(a.updateCells({CellUpdate{2, CostGrid::LETHAL}}).ok());
  EXPECT_EQ(a.plan({0, 0}, {4, 0}).status, PlanStatus::NO_PATH);
  EXPECT_EQ(a.updateWindow(3, 0, 3, 1, {0, 0, 0}).code, PlanStatus::INVALID_INPUT);
  EXPECT_EQ(a.updateWindow(1, 0, 3, 1, {0, 0}).code, PlanStatus::INVALID_INPUT);
  ASSERT_TRUE(a.updateWindow(1, 0, 3, 1, {126, 0, 126}).ok());
  // Edges: 1.25, 1.25, 1.25, 1.25 (each touches one cost-126 cell).
  EXPECT_NEAR(a.plan({0, 0}, {4, 0}).cost, 5.0, 1e-12);
  CostGrid g = uniformGrid(5, 1);
  ASSERT_TRUE(a.updateMap(g).ok());
  EXPECT_NEAR(a.plan({0, 0}, {4, 0}).cost, 4.0, 1e-12);
  g = uniformGrid(6, 1);  // new geometry: a full reset
  ASSERT_TRUE(a.updateMap(g).ok());
  EXPECT_EQ(a.grid().width, 6);
  EXPECT_NEAR(a.plan({0, 0}, {5, 0}).cost, 5.0, 1e-12);
}

TEST(CostGrid, WorldCellConversion)
{
  CostGrid g = uniformGrid(10, 20, 0, 0.05);
  g.origin_x = -1.0;
  g.origin_y = 2.0;
  Cell c{7, 7};
  EXPECT_TRUE(g.worldToCell(-1.0 + 0.05 * 3.5, 2.0 + 0.05 * 19.9, c));
  EXPECT_EQ(c, (Cell{3, 19}));
  EXPECT_FALSE(g.worldToCell(-1.01, 2.5, c));
  EXPECT_FALSE(g.worldToCell(0.0, 2.0 + 0.05 * 20, c));
  EXPECT_FALSE(g.worldToCell(std::nan(""), 2.5, c));
  EXPECT_EQ(c, (Cell{3, 19}));  // untouched on failure
  double wx = 0, wy = 0;
  g.cellToWorld(Cell{3, 19}, wx, wy);
  EXPECT_NEAR(wx, -1.0 + 0.175, 1e-12);
  EXPECT_NEAR(wy, 2.0 + 0.975, 1e-12);
  EXPECT_EQ(g.index(3, 19), 193);
  EXPECT_EQ(g.cell(193), (Cell{3, 19}));
}

TEST(GridCostModel, EdgeCostFormula)
{
  CostGrid g = uniformGrid(2, 2, 0, 0.1);
  g.costs[0] = 252;
  g.costs[3] = 63;
  PlannerConfig c;
  c.cost_weight = 2.0;
  const GridCostModel m(g, c);
  // F = round(5000 * (1 + 2 * cost / 252)): 15000 for 252, 5000 for 0.
  EXPECT_EQ(GridCostModel::halfEdgeUnits(252, c, false), 15000);
  EXPECT_EQ(m.edgeUnits(0, 1), 20000);
  EXPECT_NEAR(m.edgeCost(0, 1), 0.2, 1e-12);
  // FD = round(7071 * f): 21213 for 252, round(10606.5) = 10607 for 63.
  EXPECT_EQ(m.edgeUnits(0, 3), 21213 + 10607);
  EXPECT_EQ(m.edgeUnits(3, 0), m.edgeUnits(0, 3));
  EXPECT_EQ(m.edgeUnits(0, 0), GridCostModel::kInfinite);
  EXPECT_TRUE(std::isinf(m.edgeCost(0, 0)));
  EXPECT_EQ(GridCostModel::heuristicUnits(5, -2), 3 * 10000 + 2 * 14142);
  EXPECT_NEAR(m.heuristic({0, 0}, {5, 2}), 0.1 * (3 + 2 * 1.4142), 1e-12);
  EXPECT_EQ(m.pathUnits({{0, 0}, {1, 0}, {1, 1}}), 20000 + 5000 + 5000 * 1.5);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
