// D* Lite: same cost as A* on fixed and random maps, before and after changes and start
// moves; incremental repair vs from-scratch fallback; status codes; hand-computed costs.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "e2map_planner/astar.hpp"
#include "e2map_planner/dstar_lite.hpp"
#include "test_dstar_maps.hpp"

using e2map::AStar;
using e2map::Cell;
using e2map::CellUpdate;
using e2map::DStarLite;
using e2map::PlannerConfig;
using e2map::PlanResult;
using e2map::PlanStatus;
using e2map::costmap::Costmap2D;
using e2map::test::at;
namespace costmap = e2map::costmap;
using e2map::test::blob;
using e2map::test::randomGrid;
using e2map::test::uniformGrid;
using e2map::test::validPath;

namespace
{
const double kSqrt2 = 1.4142;  // diagonal step in the integer cost metric (14142 units)

// Feeds changes to the planner and applies them to the test's copy of the map.
void change(DStarLite& d, Costmap2D& g, const std::vector<CellUpdate>& changes)
{
  ASSERT_TRUE(d.updateCells(changes).ok());
  for (const CellUpdate& u : changes)
  {
    g.data()[static_cast<std::size_t>(u.index)] = u.cost;
  }
}

// A* cost in exact integer units (-1 when no path).
int64_t astarUnits(const Costmap2D& g, Cell s, Cell t, const PlannerConfig& c, PlanStatus* status = nullptr)
{
  AStar a;
  a.setConfig(c);
  a.setMap(g);
  const PlanResult r = a.plan(s, t);
  if (status != nullptr)
  {
    *status = r.code;
  }
  return r.ok() ? r.cost_units : -1;
}
}  // namespace

TEST(DStarLite, HandComputedCosts)
{
  DStarLite d;
  ASSERT_TRUE(d.setMap(uniformGrid(5, 1, 0, 0.05)).ok());
  PlanResult r = d.plan({0, 0}, {4, 0});
  ASSERT_EQ(r.code, PlanStatus::kOk) << r.message;
  EXPECT_NEAR(r.cost, 0.2, 1e-12);
  EXPECT_EQ(r.path.size(), 5u);

  Costmap2D g = uniformGrid(3, 2);
  g.data()[1] = costmap::kMaxNonObstacle;  // straight through costs 3, around 2 * sqrt2
  ASSERT_TRUE(d.setMap(g).ok());
  r = d.plan({0, 0}, {2, 0});
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.cost, 2 * kSqrt2, 1e-12);
  EXPECT_EQ(r.path[1], (Cell{1, 1}));
  PlannerConfig c;
  c.cost_weight = 0.5;
  ASSERT_TRUE(d.setConfig(c).ok());
  r = d.plan({0, 0}, {2, 0});
  EXPECT_NEAR(r.cost, 2.5, 1e-12);
  EXPECT_EQ(r.path[1], (Cell{1, 0}));
}

TEST(DStarLite, CornerCuttingAndLethal)
{
  Costmap2D g = uniformGrid(2, 2);
  g.data()[1] = costmap::kLethalObstacle;
  DStarLite d;
  ASSERT_TRUE(d.setMap(g).ok());
  PlanResult r = d.plan({0, 0}, {1, 1});
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.cost, 2.0, 1e-12);
  EXPECT_EQ(r.path[1], (Cell{0, 1}));
  // Block the other side cell incrementally: no diagonal squeeze, no path.
  ASSERT_TRUE(d.updateCells({CellUpdate{2, costmap::kInscribedInflatedObstacle}}).ok());
  r = d.plan({0, 0}, {1, 1});
  EXPECT_EQ(r.code, PlanStatus::kNoPath);
  EXPECT_EQ(r.message, "goal unreachable from start");
  // Reopen: the path comes back.
  ASSERT_TRUE(d.updateCells({CellUpdate{2, 0}}).ok());
  r = d.plan({0, 0}, {1, 1});
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.cost, 2.0, 1e-12);
}

TEST(DStarLite, StatusCodes)
{
  Costmap2D g = uniformGrid(4, 4);
  g.setCost(1, 1, costmap::kLethalObstacle);
  DStarLite d;
  EXPECT_EQ(d.plan({0, 0}, {3, 3}).code, PlanStatus::kNoMap);
  EXPECT_EQ(d.replan().code, PlanStatus::kNoMap);
  ASSERT_TRUE(d.setMap(g).ok());
  EXPECT_EQ(d.replan().code, PlanStatus::kInvalidInput);
  EXPECT_EQ(d.plan({1, 1}, {3, 3}).code, PlanStatus::kStartBlocked);
  EXPECT_EQ(d.plan({0, 0}, {1, 1}).code, PlanStatus::kGoalBlocked);
  EXPECT_EQ(d.plan({4, 0}, {3, 3}).code, PlanStatus::kStartOutOfMap);
  EXPECT_EQ(d.plan({0, 0}, {0, -1}).code, PlanStatus::kGoalOutOfMap);
  EXPECT_EQ(d.setGoal({9, 9}).code, PlanStatus::kGoalOutOfMap);
  EXPECT_EQ(d.setStart({9, 9}).code, PlanStatus::kStartOutOfMap);
  ASSERT_TRUE(d.plan({0, 0}, {3, 3}).ok());
  // The goal becomes blocked after a plan, then the start.
  ASSERT_TRUE(d.updateCells({CellUpdate{at(g, 3, 3), costmap::kLethalObstacle}}).ok());
  EXPECT_EQ(d.replan().code, PlanStatus::kGoalBlocked);
  ASSERT_TRUE(d.updateCells({CellUpdate{at(g, 3, 3), 0}, CellUpdate{at(g, 0, 0), costmap::kNoInformation}}).ok());
  EXPECT_EQ(d.replan().code, PlanStatus::kStartBlocked);
  ASSERT_TRUE(d.updateCells({CellUpdate{at(g, 0, 0), 0}}).ok());
  const PlanResult r = d.replan();
  ASSERT_TRUE(r.ok());
  // (1,1) blocked and no corner cutting next to it: 4 straight steps and 1 diagonal, e.g.
  // (0,0) (1,0) (2,0) (3,1) (3,2) (3,3).
  EXPECT_NEAR(r.cost, 4 + kSqrt2, 1e-12);
}

TEST(DStarLite, AllowUnknown)
{
  Costmap2D g = uniformGrid(5, 3);
  for (int y = 0; y < 3; ++y)
  {
    g.setCost(2, y, costmap::kNoInformation);
  }
  DStarLite d;
  ASSERT_TRUE(d.setMap(g).ok());
  EXPECT_EQ(d.plan({0, 1}, {4, 1}).code, PlanStatus::kNoPath);
  PlannerConfig c;
  c.allow_unknown = true;
  c.unknown_cost = costmap::kMaxNonObstacle;
  ASSERT_TRUE(d.setConfig(c).ok());
  const PlanResult r = d.plan({0, 1}, {4, 1});
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.cost, 5.0, 1e-12);
}

TEST(DStarLite, EqualsAStarOnRandomMaps)
{
  const PlannerConfig c;
  for (unsigned seed = 1; seed <= 8; ++seed)
  {
    const Costmap2D g = randomGrid(60, 50, 0.2, seed);
    const Cell s{0, 0}, t{59, 49};
    DStarLite d;
    ASSERT_TRUE(d.setMap(g).ok());
    const PlanResult r = d.plan(s, t);
    PlanStatus as = PlanStatus::kOk;
    const int64_t ac = astarUnits(g, s, t, c, &as);
    ASSERT_EQ(r.code, as) << "seed " << seed << ": " << r.message;
    if (r.ok())
    {
      EXPECT_EQ(r.cost_units, ac) << "seed " << seed;
      EXPECT_TRUE(validPath(g, c, r.path, s, t));
    }
  }
}

// Random local and wide changes while the robot moves along the path: after each change
// D* Lite (repaired or from scratch) has exactly the A* cost on the changed map.
TEST(DStarLite, EqualsAStarAfterChangesAndMoves)
{
  PlannerConfig c;
  c.cost_weight = 2.0;
  c.repair_budget_fraction = 1e9;  // always repair (except near-goal / many changes): test the repair
  int repaired = 0, checks = 0;
  for (unsigned seed = 11; seed <= 16; ++seed)
  {
    Costmap2D g = randomGrid(64, 64, 0.15, seed);
    std::mt19937 rng(seed);
    DStarLite d;
    ASSERT_TRUE(d.setConfig(c).ok());
    ASSERT_TRUE(d.setMap(g).ok());
    Cell s{0, 0};
    const Cell t{63, 63};
    PlanResult r = d.plan(s, t);
    ASSERT_TRUE(r.ok()) << r.message;
    for (int step = 0; step < 25; ++step)
    {
      // Move a few cells along the current path (km update).
      if (r.ok() && r.path.size() > 4)
      {
        s = r.path[std::min<std::size_t>(3, r.path.size() - 1)];
      }
      std::vector<CellUpdate> changes;
      const int kind = static_cast<int>(rng() % 4);
      if (kind == 0 && r.ok())
      {  // obstacle blob on the path ahead
        const Cell p = r.path[r.path.size() / 3];
        changes = blob(g, p.x, p.y, static_cast<int>(rng() % 3), costmap::kLethalObstacle);
      }
      else if (kind == 1)
      {  // cost increase / decrease blobs anywhere
        for (int k = 0; k < 3; ++k)
        {
          auto b = blob(g, static_cast<int>(rng() % 64), static_cast<int>(rng() % 64), 1 + static_cast<int>(rng() % 3),
                        static_cast<uint8_t>(rng() % (costmap::kMaxNonObstacle + 1)));
          changes.insert(changes.end(), b.begin(), b.end());
        }
      }
      else if (kind == 2)
      {  // clear obstacles around a random cell
        changes = blob(g, static_cast<int>(rng() % 64), static_cast<int>(rng() % 64), 2, 0);
      }
      else
      {  // scattered single-cell flips
        for (int k = 0; k < 40; ++k)
        {
          changes.push_back(CellUpdate{static_cast<int>(rng() % g.cells().size()),
                                       static_cast<uint8_t>((rng() % 2) ? costmap::kLethalObstacle : rng() % 200)});
        }
      }
      // Keep the start and goal free so the comparison stays about paths.
      for (CellUpdate& u : changes)
      {
        if (u.index == at(g, s) || u.index == at(g, t))
        {
          u.cost = 0;
        }
        g.data()[static_cast<std::size_t>(u.index)] = u.cost;
      }
      ASSERT_TRUE(d.updateCells(changes).ok());
      r = d.plan(s, t);
      PlanStatus as = PlanStatus::kOk;
      const int64_t ac = astarUnits(g, s, t, c, &as);
      ASSERT_EQ(r.code, as) << "seed " << seed << " step " << step << ": " << r.message;
      ++checks;
      if (r.ok())
      {
        EXPECT_EQ(r.cost_units, ac) << "seed " << seed << " step " << step;
        EXPECT_TRUE(validPath(g, c, r.path, s, t));
        EXPECT_EQ(e2map::GridCostModel(g, c).pathUnits(r.path), r.cost_units);
      }
      repaired += r.repaired ? 1 : 0;
    }
  }
  EXPECT_EQ(checks, 150);
  EXPECT_GT(repaired, 75);  // most small changes are repaired, not replanned
}

TEST(DStarLite, MoveStartUpdatesKmAndRepairs)
{
  const Costmap2D g = randomGrid(80, 80, 0.15, 5);
  const PlannerConfig c;
  DStarLite d;
  ASSERT_TRUE(d.setMap(g).ok());
  const Cell t{79, 79};
  ASSERT_TRUE(d.setGoal(t).ok());
  ASSERT_TRUE(d.setStart({0, 0}).ok());
  PlanResult r = d.replan();
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r.repaired);
  EXPECT_EQ(d.lastScratchReason(), "first plan");
  const int64_t first_cost = r.cost_units;
  // Walk along the path: each replan is a repair, the remaining cost drops by the step cost.
  const e2map::GridCostModel model(g, c);
  std::vector<Cell> walked = {r.path.front()};
  for (int k = 0; k < 10; ++k)
  {
    const std::vector<Cell> old = r.path;
    const Cell next = old[2];
    ASSERT_TRUE(d.moveStart(next).ok());
    r = d.replan();
    ASSERT_TRUE(r.ok());
    EXPECT_TRUE(r.repaired);
    EXPECT_EQ(r.path.front(), next);
    EXPECT_EQ(r.cost_units, astarUnits(g, next, t, c));
    walked.push_back(old[1]);
    walked.push_back(next);
  }
  walked.insert(walked.end(), r.path.begin() + 1, r.path.end());
  EXPECT_EQ(model.pathUnits(walked), first_cost);  // following the plan stays optimal
  // Moving the start far away (teleport) still gives the A* cost.
  ASSERT_TRUE(d.moveStart({40, 2}).ok());
  if (g.cost(40, 2) < costmap::kInscribedInflatedObstacle)
  {
    r = d.replan();
    PlanStatus as;
    const int64_t ac = astarUnits(g, {40, 2}, t, c, &as);
    ASSERT_EQ(r.code, as);
    if (r.ok())
    {
      EXPECT_EQ(r.cost_units, ac);
    }
  }
}

TEST(DStarLite, FallsBackToScratchForLargeOrNearGoalChanges)
{
  Costmap2D g = randomGrid(100, 100, 0.1, 3);
  DStarLite d;
  PlannerConfig c0;
  c0.repair_budget_fraction = 1.0;  // small map: allow repairs up to a fresh search's work
  ASSERT_TRUE(d.setConfig(c0).ok());
  ASSERT_TRUE(d.setMap(g).ok());
  const Cell s{0, 0}, t{99, 99};
  ASSERT_TRUE(d.plan(s, t).ok());
  // A local change near the start: repaired.
  change(d, g, blob(g, 5, 5, 1, 200));
  PlanResult r = d.plan(s, t);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r.repaired);
  EXPECT_EQ(d.lastScratchReason(), "");
  EXPECT_EQ(r.cost_units, astarUnits(g, s, t, c0));
  // Near the goal: from scratch.
  change(d, g, blob(g, 95, 95, 1, 100));
  r = d.plan(s, t);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r.repaired);
  EXPECT_EQ(d.lastScratchReason(), "change near goal");
  EXPECT_EQ(r.cost_units, astarUnits(g, s, t, c0));
  // More than 5 % of the cells (41 * 41 = 1681 > 500 minus those already at 150): from scratch.
  const std::vector<CellUpdate> big = blob(g, 50, 50, 20, 150);
  std::size_t differ = 0;
  for (const CellUpdate& u : big)
  {
    differ += g.data()[static_cast<std::size_t>(u.index)] != 150 ? 1 : 0;
  }
  change(d, g, big);
  EXPECT_EQ(d.pendingChanges(), differ);
  EXPECT_GT(differ, 1600u);
  r = d.plan(s, t);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r.repaired);
  EXPECT_EQ(d.lastScratchReason(), "many changes");
  EXPECT_EQ(d.pendingChanges(), 0u);
  EXPECT_EQ(r.cost_units, astarUnits(g, s, t, c0));
  // A new goal: from scratch.
  r = d.plan(s, {98, 99});
  EXPECT_FALSE(r.repaired);
  EXPECT_EQ(d.lastScratchReason(), "new goal");
  // A tiny repair budget forces the fallback, with the same result.
  PlannerConfig c;
  c.repair_budget_fraction = 1e-6;
  c.goal_vicinity_cells = -1.0;
  ASSERT_TRUE(d.setConfig(c).ok());
  ASSERT_TRUE(d.plan(s, t).ok());
  change(d, g, blob(g, 40, 40, 3, costmap::kLethalObstacle));
  r = d.plan(s, t);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r.repaired);
  EXPECT_EQ(d.lastScratchReason(), "repair budget exceeded");
  EXPECT_EQ(r.cost_units, astarUnits(g, s, t, c));
}

TEST(DStarLite, RepairDoesLessWorkThanScratch)
{
  const Costmap2D g = randomGrid(200, 200, 0.15, 9);
  DStarLite d;
  ASSERT_TRUE(d.setMap(g).ok());
  const Cell s{0, 0}, t{199, 199};
  PlanResult r = d.plan(s, t);
  ASSERT_TRUE(r.ok());
  const std::size_t scratch = r.expansions;
  const Cell p = r.path[6];
  ASSERT_TRUE(d.updateCells(blob(g, p.x, p.y, 1, costmap::kLethalObstacle)).ok());
  r = d.plan(s, t);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r.repaired);
  EXPECT_LT(r.expansions * 10, scratch);
}

TEST(DStarLite, MaxExpansions)
{
  PlannerConfig c;
  c.max_expansions = 10;
  DStarLite d;
  ASSERT_TRUE(d.setConfig(c).ok());
  ASSERT_TRUE(d.setMap(uniformGrid(50, 50)).ok());
  const PlanResult r = d.plan({0, 0}, {49, 49});
  EXPECT_EQ(r.code, PlanStatus::kNoPath);
  EXPECT_EQ(r.message, "no path found within max_expansions");
  c.max_expansions = 0;
  ASSERT_TRUE(d.setConfig(c).ok());
  EXPECT_EQ(d.plan({0, 0}, {49, 49}).cost_units, 49 * 14142);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
