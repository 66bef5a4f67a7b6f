// Emotion -> cost 0..100 with a fixed normalisation.
#include <gtest/gtest.h>

#include <e2map_core/cost_mapping.hpp>
#include <e2map_core/event_update.hpp>

#include <cmath>

using namespace e2map;

namespace
{
E2Map isolatedObstacle()
{
  const GridGeometry g(0.05, 0.0, 0.0, 41, 41);
  std::vector<int8_t> occ(g.size(), kFreeCell);
  occ[g.index(20, 20)] = kOccupiedCell;
  occ[g.index(0, 40)] = kUnknownCell;
  E2Map map;
  EXPECT_EQ(map.create(g, occ, EmotionConfig()), "");
  return map;
}
}  // namespace

TEST(CostMapping, ReferenceAndValues)
{
  const E2Map map = isolatedObstacle();
  const double ref = costReference(map, CostConfig());
  EXPECT_NEAR(ref, 1.0 / (16.0 * M_PI), 1e-12);  // 1 / (2 pi (sigma0 / 0.05)^2), (sigma0 / 0.05)^2 = 8
  CostConfig fixed;
  fixed.reference = 0.5;
  EXPECT_EQ(costReference(map, fixed), 0.5);
  const std::vector<int8_t> cost = computeCostGrid(map, ref);
  const GridGeometry& g = map.geometry();
  EXPECT_EQ(cost[g.index(20, 20)], 100);  // obstacle: lethal
  EXPECT_EQ(cost[g.index(0, 40)], -1);    // unknown
  // Neighbour: 99 * exp(-1 / (2 sigma^2)) = 99 * 0.93941 = 93.0 -> 93; (22, 20): 99 * exp(-4 / 16) = 77.1 -> 77.
  EXPECT_EQ(cost[g.index(21, 20)], 93);
  EXPECT_EQ(cost[g.index(22, 20)], 77);
  EXPECT_EQ(cost[g.index(21, 21)], 87);              // 99 * exp(-2 / 16) = 87.37
  EXPECT_EQ(cost[g.index(29, 20)], 1);               // 99 * exp(-81 / 16) = 0.63 -> 1
  EXPECT_EQ(cost[g.index(30, 20)], 0);               // truncated
  EXPECT_EQ(emotionCost(1.0f, kFreeCell, ref), 99);  // saturates below lethal
  EXPECT_EQ(emotionCost(0.0f, kFreeCell, ref), 0);
  EXPECT_EQ(emotionCost(0.5f, kUnknownCell, ref), -1);
}

TEST(CostMapping, WindowUpdateEqualsFullAndNormalisationIsFixed)
{
  const GridGeometry g(0.05, 0.0, 0.0, 120, 80);
  std::vector<int8_t> occ(g.size(), kFreeCell);
  for (int x = 10; x < 110; ++x)
    occ[g.index(x, 40)] = kOccupiedCell;
  E2Map map;
  ASSERT_EQ(map.create(g, occ, EmotionConfig()), "");
  const double ref = costReference(map, CostConfig());
  std::vector<int8_t> cost = computeCostGrid(map, ref);
  const std::vector<int8_t> before = cost;
  EventRequest ev;
  ev.robot_x = 30.5 * 0.05;
  ev.robot_y = 48.5 * 0.05;
  ev.score = 6.0;
  const EventResult r = applyEvent(map, ev);
  ASSERT_TRUE(r.ok()) << r.message;
  const CellWindow w = updateCostGrid(map, ref, r.window, cost);
  EXPECT_EQ(w.min_x, r.window.min_x);
  EXPECT_EQ(w.width(), r.window.width());
  EXPECT_EQ(cost, computeCostGrid(map, ref));
  EXPECT_EQ(costReference(map, CostConfig()), ref);  // unchanged by the event
  // Far from the event the cost did not move; near it, it grew.
  EXPECT_EQ(cost[g.index(90, 45)], before[g.index(90, 45)]);
  EXPECT_GT(cost[g.index(30, 52)], before[g.index(30, 52)]);
  // The window extract is row by row from (x0, y0).
  const std::vector<int8_t> part = extractWindow(cost, g, w);
  ASSERT_EQ(part.size(), w.area());
  EXPECT_EQ(part[0], cost[g.index(w.min_x, w.min_y)]);
  EXPECT_EQ(part[w.width() + 1], cost[g.index(w.min_x + 1, w.min_y + 1)]);
  EXPECT_EQ(part.back(), cost[g.index(w.max_x - 1, w.max_y - 1)]);
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
