// A* reference planner and the shared GridPlanner API: exact costs on hand-computed maps,
// status codes, corner cutting, unknown cells, input validation.
#include <gtest/gtest.h>

#include <cmath>

#include "e2map_planner/astar.hpp"
#include "test_dstar_maps.hpp"

using e2map::AStar;
using e2map::Cell;
using e2map::CellUpdate;
using e2map::GridCostModel;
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
const double kSqrt2 = 1.4142;  // diagonal step in the integer cost metric (14142 units)

PlanResult planOn(const Costmap2D& g, Cell s, Cell t, const PlannerConfig& c = PlannerConfig())
{
  AStar a;
  EXPECT_TRUE(a.setConfig(c).ok());
  EXPECT_TRUE(a.setMap(g).ok());
  return a.plan(s, t);
}
}  // namespace

TEST(AStar, StraightCorridorCostIsLength)
{
  const Costmap2D g = uniformGrid(5, 1, 0, 0.05);
  const PlanResult r = planOn(g, {0, 0}, {4, 0});
  ASSERT_EQ(r.code, PlanStatus::kOk) << r.message;
  EXPECT_NEAR(r.cost, 4 * 0.05, 1e-12);
  ASSERT_EQ(r.path.size(), 5u);
  EXPECT_EQ(r.path.front(), (Cell{0, 0}));
  EXPECT_EQ(r.path.back(), (Cell{4, 0}));
}

TEST(AStar, DiagonalCostIsSqrt2PerStep)
{
  const Costmap2D g = uniformGrid(3, 3, 0, 0.05);
  const PlanResult r = planOn(g, {0, 0}, {2, 2});
  ASSERT_EQ(r.code, PlanStatus::kOk);
  EXPECT_NEAR(r.cost, 2 * kSqrt2 * 0.05, 1e-12);
  EXPECT_EQ(r.path.size(), 3u);
}

TEST(AStar, CellCostIsAdditiveWithWeight)
{
  // 3 x 1 corridor, middle cost 126: each edge costs 1 * (1 + (0 + 126/252) / 2) = 1.25.
  Costmap2D g = uniformGrid(3, 1);
  g.data()[1] = 126;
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
  Costmap2D g = uniformGrid(3, 2);
  g.data()[1] = costmap::kMaxNonObstacle;
  const PlanResult r = planOn(g, {0, 0}, {2, 0});
  ASSERT_EQ(r.code, PlanStatus::kOk);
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
  Costmap2D g = uniformGrid(7, 5);
  for (int y = 0; y < 4; ++y)
  {
    g.setCost(3, y, (y % 2) ? costmap::kLethalObstacle : costmap::kInscribedInflatedObstacle);
  }
  const PlanResult r = planOn(g, {0, 0}, {6, 0});
  ASSERT_EQ(r.code, PlanStatus::kOk);
  for (const Cell& c : r.path)
  {
    EXPECT_LT(g.cost(c.x, c.y), costmap::kInscribedInflatedObstacle);
  }
  EXPECT_TRUE(validPath(g, PlannerConfig(), r.path, {0, 0}, {6, 0}));
  // Shortest: (0,0) -> 3 diagonals to (3,3)? No: (3,3) is blocked, the gap is (3,4):
  // (0,0)->(1,1)->(2,2)->(2,3)? Corner rule forbids (2,3)->(3,4) because (3,3) is blocked, so
  // (2,3)->(2,4)->(3,4)->(4,4)->(4,3)->(5,2)->(6,1)->(6,0):
  // diagonals (0,0)->(1,1)->(2,2), (4,3)->(5,2)->(6,1); straight (2,2)->(2,3)->(2,4)->(3,4)->(4,4)->(4,3), (6,1)->(6,0)
  EXPECT_NEAR(r.cost, 4 * kSqrt2 + 6.0, 1e-12);
  // lethal_cost 254 makes INSCRIBED cells passable (weighing like 252).
  PlannerConfig c;
  c.lethal_cost = costmap::kLethalObstacle;
  const PlanResult r2 = planOn(g, {0, 0}, {6, 0}, c);
  ASSERT_EQ(r2.code, PlanStatus::kOk);
  EXPECT_LT(r2.cost, r.cost);
}

TEST(AStar, NoCornerCutting)
{
  Costmap2D g = uniformGrid(2, 2);
  g.data()[1] = costmap::kLethalObstacle;  // (1, 0)
  const PlanResult r = planOn(g, {0, 0}, {1, 1});
  ASSERT_EQ(r.code, PlanStatus::kOk);
  EXPECT_NEAR(r.cost, 2.0, 1e-12);  // via (0, 1), not the diagonal
  ASSERT_EQ(r.path.size(), 3u);
  EXPECT_EQ(r.path[1], (Cell{0, 1}));
  g.data()[2] = costmap::kLethalObstacle;  // (0, 1) too: the diagonal squeeze is forbidden
  const PlanResult r2 = planOn(g, {0, 0}, {1, 1});
  EXPECT_EQ(r2.code, PlanStatus::kNoPath);
  EXPECT_FALSE(r2.message.empty());
  EXPECT_TRUE(r2.path.empty());
}

TEST(AStar, UnreachableGoalGivesNoPathWithMessage)
{
  Costmap2D g = uniformGrid(9, 9);
  for (int i = 0; i < 9; ++i)
  {
    g.setCost(4, i, costmap::kLethalObstacle);
  }
  const PlanResult r = planOn(g, {0, 0}, {8, 8});
  EXPECT_EQ(r.code, PlanStatus::kNoPath);
  EXPECT_EQ(r.message, "goal unreachable from start");
  EXPECT_TRUE(r.path.empty());
}

TEST(AStar, StatusCodesForBadStartAndGoal)
{
  Costmap2D g = uniformGrid(4, 4);
  g.setCost(1, 1, costmap::kLethalObstacle);
  g.setCost(2, 2, costmap::kNoInformation);
  AStar a;
  EXPECT_EQ(a.plan({0, 0}, {3, 3}).code, PlanStatus::kNoMap);
  ASSERT_TRUE(a.setMap(g).ok());
  EXPECT_EQ(a.plan({1, 1}, {3, 3}).code, PlanStatus::kStartBlocked);
  EXPECT_EQ(a.plan({0, 0}, {1, 1}).code, PlanStatus::kGoalBlocked);
  EXPECT_EQ(a.plan({0, 0}, {2, 2}).code, PlanStatus::kGoalBlocked);  // unknown
  EXPECT_EQ(a.plan({-1, 0}, {3, 3}).code, PlanStatus::kStartOutOfMap);
  EXPECT_EQ(a.plan({0, 0}, {3, 4}).code, PlanStatus::kGoalOutOfMap);
  const PlanResult r = a.plan({1, 1}, {3, 3});
  EXPECT_EQ(r.message, "start (1, 1) is blocked (cost 254)");
  EXPECT_STREQ(e2map::toString(PlanStatus::kStartBlocked), "start_blocked");
  EXPECT_STREQ(e2map::toString(PlanStatus::kOk), "ok");
  EXPECT_STREQ(e2map::toString(PlanStatus::kNoPath), "no_path");
  const PlanResult same = a.plan({0, 0}, {0, 0});
  ASSERT_EQ(same.code, PlanStatus::kOk);
  EXPECT_EQ(same.path.size(), 1u);
  EXPECT_EQ(same.cost, 0.0);
}

TEST(AStar, AllowUnknown)
{
  // A column of unknown cells separates start and goal.
  Costmap2D g = uniformGrid(5, 3);
  for (int y = 0; y < 3; ++y)
  {
    g.setCost(2, y, costmap::kNoInformation);
  }
  EXPECT_EQ(planOn(g, {0, 1}, {4, 1}).code, PlanStatus::kNoPath);
  PlannerConfig c;
  c.allow_unknown = true;
  const PlanResult r = planOn(g, {0, 1}, {4, 1}, c);
  ASSERT_EQ(r.code, PlanStatus::kOk);
  EXPECT_NEAR(r.cost, 4.0, 1e-12);            // unknown_cost 0
  c.unknown_cost = costmap::kMaxNonObstacle;  // crossing the column costs 2 * 1.5 instead of 2
  EXPECT_NEAR(planOn(g, {0, 1}, {4, 1}, c).cost, 5.0, 1e-12);
}

TEST(AStar, RejectsBadConfigAndMapWithoutChange)
{
  AStar a;
  PlannerConfig c;
  c.cost_weight = std::nan("");
  EXPECT_EQ(a.setConfig(c).code, PlanStatus::kInvalidInput);
  c = PlannerConfig();
  c.lethal_cost = 0;
  EXPECT_EQ(a.setConfig(c).code, PlanStatus::kInvalidInput);
  c = PlannerConfig();
  c.unknown_cost = costmap::kInscribedInflatedObstacle;
  EXPECT_EQ(a.setConfig(c).code, PlanStatus::kInvalidInput);
  EXPECT_EQ(a.config().cost_weight, 1.0);  // unchanged

  Costmap2D g = uniformGrid(4, 4);
  ASSERT_TRUE(a.setMap(g).ok());
  const Costmap2D empty;  // 0 x 0 cells: an invalid geometry
  const e2map::Result<PlanStatus> st = a.setMap(empty);
  EXPECT_EQ(st.code, PlanStatus::kInvalidInput);
  EXPECT_NE(st.message.find("size must be > 0"), std::string::npos) << st.message;
  EXPECT_EQ(a.updateMap(Costmap2D(0, 3, 0.05, 0.0, 0.0)).code, PlanStatus::kInvalidInput);
  EXPECT_EQ(a.grid().cells().size(), 16u);
  EXPECT_EQ(a.plan({0, 0}, {3, 3}).code, PlanStatus::kOk);
}

TEST(AStar, UpdatesChangeTheMapAndAreValidated)
{
  AStar a;
  ASSERT_TRUE(a.setMap(uniformGrid(5, 1)).ok());
  EXPECT_EQ(a.updateCells({CellUpdate{5, 0}}).code, PlanStatus::kInvalidInput);
  EXPECT_EQ(a.updateCells({CellUpdate{-1, 0}}).code, PlanStatus::kInvalidInput);
  ASSERT_TRUE(a.updateCells({CellUpdate{2, costmap::kLethalObstacle}}).ok());
  EXPECT_EQ(a.plan({0, 0}, {4, 0}).code, PlanStatus::kNoPath);
  EXPECT_EQ(a.updateWindow(3, 0, 3, 1, {0, 0, 0}).code, PlanStatus::kInvalidInput);
  EXPECT_EQ(a.updateWindow(1, 0, 3, 1, {0, 0}).code, PlanStatus::kInvalidInput);
  ASSERT_TRUE(a.updateWindow(1, 0, 3, 1, {126, 0, 126}).ok());
  // Edges: 1.25, 1.25, 1.25, 1.25 (each touches one cost-126 cell).
  EXPECT_NEAR(a.plan({0, 0}, {4, 0}).cost, 5.0, 1e-12);
  Costmap2D g = uniformGrid(5, 1);
  ASSERT_TRUE(a.updateMap(g).ok());
  EXPECT_NEAR(a.plan({0, 0}, {4, 0}).cost, 4.0, 1e-12);
  g = uniformGrid(6, 1);  // new geometry: a full reset
  ASSERT_TRUE(a.updateMap(g).ok());
  EXPECT_EQ(a.grid().sizeX(), 6);
  EXPECT_NEAR(a.plan({0, 0}, {5, 0}).cost, 5.0, 1e-12);
}

TEST(CellHelpers, WorldCellConversion)
{
  const e2map::GridGeometry g(0.05, -1.0, 2.0, 10, 20);
  Cell c{7, 7};
  EXPECT_TRUE(e2map::worldToCell(g, -1.0 + 0.05 * 3.5, 2.0 + 0.05 * 19.9, c));
  EXPECT_EQ(c, (Cell{3, 19}));
  EXPECT_FALSE(e2map::worldToCell(g, -1.01, 2.5, c));
  EXPECT_FALSE(e2map::worldToCell(g, 0.0, 2.0 + 0.05 * 20, c));
  EXPECT_FALSE(e2map::worldToCell(g, std::nan(""), 2.5, c));
  EXPECT_EQ(c, (Cell{3, 19}));  // untouched on failure
  double wx = 0, wy = 0;
  e2map::cellToWorld(g, Cell{3, 19}, wx, wy);
  EXPECT_NEAR(wx, -1.0 + 0.175, 1e-12);
  EXPECT_NEAR(wy, 2.0 + 0.975, 1e-12);
  EXPECT_EQ(e2map::cellIndex(g, Cell{3, 19}), 193);
  EXPECT_EQ(e2map::cellOf(g, 193), (Cell{3, 19}));
  EXPECT_TRUE(e2map::inside(g, Cell{9, 19}));
  EXPECT_FALSE(e2map::inside(g, Cell{10, 0}));
}

TEST(GridCostModel, EdgeCostFormula)
{
  Costmap2D g = uniformGrid(2, 2, 0, 0.1);
  g.data()[0] = costmap::kMaxNonObstacle;
  g.data()[3] = 63;
  PlannerConfig c;
  c.cost_weight = 2.0;
  const GridCostModel m(g, c);
  // F = round(5000 * (1 + 2 * cost / 252)): 15000 for 252, 5000 for 0.
  EXPECT_EQ(GridCostModel::halfEdgeUnits(costmap::kMaxNonObstacle, c, false), 15000);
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
