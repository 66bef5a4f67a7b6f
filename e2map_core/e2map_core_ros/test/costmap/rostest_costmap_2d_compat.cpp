// Compatibility suite, layer part: the scenarios of costmap_2d's inflation_tests,
// obstacle_tests and static layer (ros-planning/navigation, costmap_2d/test), re-written on our
// layer classes. costmap_2d's set-up: a LayeredCostmap of 1 m cells, the 10 x 10 test map
// (TenByTen: 20 occupied cells, drawn below), the obstacle layer fed with observations kept for
// good (addStaticObservation, ranges 100 m), the inflation layer with cost_scaling_factor 1.
// Each check asserts costmap_2d's value, or our documented value (e2map_core_ros/README.md,
// "Differences from costmap_2d") with the reason next to it. The layers are made directly (this
// binary links the plugin library and never uses pluginlib).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <ros/ros.h>

#include "e2map_core/costmap/layered_costmap.hpp"
#include "e2map_core_ros/costmap/inflation_layer.hpp"
#include "e2map_core_ros/costmap/obstacle_layer.hpp"
#include "e2map_core_ros/costmap/static_layer.hpp"

using namespace e2map::costmap;

namespace
{
// costmap_2d's test map, row y = 0 first (x to the right); 1 = occupied (100), 0 = free.
const int kTenByTen[10][10] = {{0, 0, 0, 0, 0, 0, 0, 1, 1, 1}, {0, 0, 0, 0, 0, 0, 0, 1, 1, 1},
                               {0, 0, 0, 1, 1, 1, 0, 0, 0, 0}, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
                               {0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 1, 0, 0, 1, 1, 1},
                               {0, 0, 0, 0, 1, 0, 0, 1, 1, 1}, {0, 0, 0, 0, 0, 0, 0, 1, 1, 1},
                               {0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0}};

// A parameter namespace of the current test (layers read their parameters there).
std::string testNs()
{
  return "/compat/" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name());
}

// costmap_2d's setRadii: a 2 length x 2 width rectangle as footprint, and the inflation radius.
void setRadii(LayeredCostmap& layers, double length, double width, double inflation_radius)
{
  layers.setFootprint({{width, length}, {width, -length}, {-width, -length}, {-width, length}});
  ros::param::set(testNs() + "/inflation/inflation_radius", inflation_radius);
  ros::param::set(testNs() + "/inflation/cost_scaling_factor", 1.0);
}

std::shared_ptr<StaticLayer> addStaticLayer(LayeredCostmap& layers)
{
  auto layer = std::make_shared<StaticLayer>();
  layers.addLayer(layer);
  layer->initialize(&layers, "static", testNs() + "/static", nullptr);
  OccupancyData map;
  map.width = 10;
  map.height = 10;
  map.resolution = 1.0;
  for (const auto& row : kTenByTen)
  {
    for (int v : row)
    {
      map.data.push_back(static_cast<std::int8_t>(v * 100));
    }
  }
  std::string error;
  EXPECT_TRUE(layer->setMap(map, error)) << error;
  return layer;
}

// The obstacle layer with access to its own grid (testRaytracing2 writes into it).
class ProbeObstacleLayer : public ObstacleLayer
{
public:
  Costmap2D& own() { return grid_; }
};

std::shared_ptr<ProbeObstacleLayer> addObstacleLayer(LayeredCostmap& layers)
{
  auto layer = std::make_shared<ProbeObstacleLayer>();
  layers.addLayer(layer);
  layer->initialize(&layers, "obstacles", testNs() + "/obstacles", nullptr);
  return layer;
}

std::shared_ptr<InflationLayer> addInflationLayer(LayeredCostmap& layers)
{
  auto layer = std::make_shared<InflationLayer>();
  layers.addLayer(layer);
  layer->initialize(&layers, "inflation", testNs() + "/inflation", nullptr);
  return layer;
}

// costmap_2d's addObservation: one point, origin (ox, oy, oz), obstacle and raytrace range
// 100 m, kept for good; marking drops points above the layer's max_obstacle_height (2 m).
void addObservation(ObstacleLayer& layer, double x, double y, double z = 0.0, double ox = 0.0, double oy = 0.0,
                    double oz = 1.0)
{
  Observation o;
  o.origin = Point3{ox, oy, oz};
  o.points = {Point3{x, y, z}};
  o.obstacle_range = 100.0;
  o.raytrace_range = 100.0;
  o.min_obstacle_height = -1e9;
  o.max_obstacle_height = 2.0;
  layer.addStaticObservation(o);
}

int countValues(const Costmap2D& costmap, std::uint8_t value, bool equal = true)
{
  int count = 0;
  for (std::uint8_t c : costmap.cells())
  {
    count += (c == value) == equal ? 1 : 0;
  }
  return count;
}

// costmap_2d's InflationLayer::computeCost for a distance in cells (1 m cells, factor 1).
std::uint8_t computeCost(double cells, double inscribed)
{
  if (cells == 0.0)
  {
    return kLethalObstacle;
  }
  if (cells <= inscribed)
  {
    return kInscribedInflatedObstacle;
  }
  return static_cast<std::uint8_t>(252.0 * std::exp(-1.0 * (cells - inscribed)));
}
}  // namespace

// ---- inflation_tests ----

TEST(InflationCompat, testAdjacentToObstacleCanStillMove)
{
  LayeredCostmap layers("frame", false);
  layers.resizeMap(10, 10, 1.0, 0.0, 0.0);
  setRadii(layers, 2.1, 2.3, 4.1);
  auto olayer = addObstacleLayer(layers);
  addInflationLayer(layers);
  addObservation(*olayer, 0, 0, 1.0);
  layers.updateMap(0, 0, 0);
  const Costmap2D& costmap = layers.costmap();
  EXPECT_EQ(costmap.cost(0, 0), kLethalObstacle);
  EXPECT_EQ(costmap.cost(1, 0), kInscribedInflatedObstacle);
  EXPECT_EQ(costmap.cost(2, 0), kInscribedInflatedObstacle);
  EXPECT_LT(costmap.cost(3, 0), kInscribedInflatedObstacle);
  EXPECT_LT(costmap.cost(2, 1), kInscribedInflatedObstacle);
  EXPECT_EQ(costmap.cost(1, 1), kInscribedInflatedObstacle);
}

TEST(InflationCompat, testInflationShouldNotCreateUnknowns)
{
  LayeredCostmap layers("frame", false);
  layers.resizeMap(10, 10, 1.0, 0.0, 0.0);
  setRadii(layers, 2.1, 2.3, 4.1);
  auto olayer = addObstacleLayer(layers);
  addInflationLayer(layers);
  addObservation(*olayer, 0, 0, 1.0);
  layers.updateMap(0, 0, 0);
  EXPECT_EQ(countValues(layers.costmap(), kNoInformation), 0);
}

TEST(InflationCompat, testCostFunctionCorrectness)
{
  LayeredCostmap layers("frame", false);
  layers.resizeMap(100, 100, 1.0, 0.0, 0.0);
  setRadii(layers, 5.0, 6.25, 10.5);
  auto olayer = addObstacleLayer(layers);
  addInflationLayer(layers);
  addObservation(*olayer, 50, 50, 1.0);
  layers.updateMap(0, 0, 0);
  const Costmap2D& map = layers.costmap();
  for (int i = 0; i <= 5; ++i)
  {
    EXPECT_GE(map.cost(50 + i, 50), kInscribedInflatedObstacle) << i;
    EXPECT_GE(map.cost(50 - i, 50), kInscribedInflatedObstacle) << i;
    EXPECT_GE(map.cost(50, 50 + i), kInscribedInflatedObstacle) << i;
    EXPECT_GE(map.cost(50, 50 - i), kInscribedInflatedObstacle) << i;
  }
  // the decay out to ceil(10.5) = 11 cells (the reach that differed before issue 15)
  for (int i = 6; i <= 11; ++i)
  {
    EXPECT_EQ(map.cost(50 + i, 50), computeCost(i, 5.0)) << i;
  }
}

TEST(InflationCompat, testInflationOrderCorrectness)
{
  LayeredCostmap layers("frame", false);
  layers.resizeMap(10, 10, 1.0, 0.0, 0.0);
  const double inflation_radius = 4.1;
  setRadii(layers, 2.1, 2.3, inflation_radius);
  auto olayer = addObstacleLayer(layers);
  addInflationLayer(layers);
  addObservation(*olayer, 4, 4, 1.0);
  addObservation(*olayer, 5, 5, 1.0);
  layers.updateMap(0, 0, 0);
  // costmap_2d's validatePointInflation: no cell within the radius of a source costs less
  // than the rule at its distance from that source
  int checked = 0;
  for (const auto& src : {std::make_pair(4, 4), std::make_pair(5, 5)})
  {
    for (int y = 0; y < 10; ++y)
    {
      for (int x = 0; x < 10; ++x)
      {
        const double d = std::hypot(x - src.first, y - src.second);
        if (d <= inflation_radius)
        {
          EXPECT_GE(layers.costmap().cost(x, y), computeCost(d, 2.1)) << x << ", " << y;
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 80);
}

TEST(InflationCompat, testInflation)
{
  LayeredCostmap layers("frame", false);
  setRadii(layers, 1, 1, 1);
  addStaticLayer(layers);
  auto olayer = addObstacleLayer(layers);
  addInflationLayer(layers);
  const Costmap2D& costmap = layers.costmap();
  layers.updateMap(0, 0, 0);
  EXPECT_EQ(countValues(costmap, kLethalObstacle), 20);
  EXPECT_EQ(countValues(costmap, kInscribedInflatedObstacle), 28);
  addObservation(*olayer, 0, 0, 0.4);
  layers.updateMap(0, 0, 0);
  EXPECT_EQ(countValues(costmap, kLethalObstacle) + countValues(costmap, kInscribedInflatedObstacle), 51);
  // (2, 0): its ray clears (0, 0) and (1, 0), but the kept observation at (0, 0) marks it again
  // in the same cycle (observation persistence; before issue 15: 52)
  addObservation(*olayer, 2, 0);
  layers.updateMap(0, 0, 0);
  EXPECT_EQ(countValues(costmap, kLethalObstacle) + countValues(costmap, kInscribedInflatedObstacle), 54);
  addObservation(*olayer, 1, 9);
  layers.updateMap(0, 0, 0);
  EXPECT_EQ(costmap.cost(1, 9), kLethalObstacle);
  EXPECT_EQ(costmap.cost(0, 9), kInscribedInflatedObstacle);
  EXPECT_EQ(costmap.cost(2, 9), kInscribedInflatedObstacle);
  addObservation(*olayer, 0, 9);
  layers.updateMap(0, 0, 0);
  EXPECT_EQ(costmap.cost(0, 9), kLethalObstacle);
}

TEST(InflationCompat, testInflation2)
{
  LayeredCostmap layers("frame", false);
  setRadii(layers, 1, 1, 1);
  addStaticLayer(layers);
  auto olayer = addObstacleLayer(layers);
  addInflationLayer(layers);
  addObservation(*olayer, 1, 1, 1.0);
  addObservation(*olayer, 2, 1, 1.0);
  addObservation(*olayer, 2, 2, 1.0);
  layers.updateMap(0, 0, 0);
  EXPECT_EQ(layers.costmap().cost(2, 3), kInscribedInflatedObstacle);
  EXPECT_EQ(layers.costmap().cost(3, 3), kInscribedInflatedObstacle);
}

TEST(InflationCompat, testInflation3)
{
  LayeredCostmap layers("frame", false);
  layers.resizeMap(10, 10, 1.0, 0.0, 0.0);
  setRadii(layers, 1, 1.75, 3);
  auto olayer = addObstacleLayer(layers);
  addInflationLayer(layers);
  const Costmap2D& costmap = layers.costmap();
  EXPECT_EQ(countValues(costmap, kLethalObstacle), 0);
  EXPECT_EQ(countValues(costmap, kInscribedInflatedObstacle), 0);
  addObservation(*olayer, 5, 5, 1.0);
  layers.updateMap(0, 0, 0);
  EXPECT_EQ(countValues(costmap, kFreeSpace, false), 29);
  EXPECT_EQ(countValues(costmap, kLethalObstacle), 1);
  EXPECT_EQ(countValues(costmap, kInscribedInflatedObstacle), 4);
  layers.updateMap(0, 0, 0);  // again: no change
  EXPECT_EQ(countValues(costmap, kFreeSpace, false), 29);
  EXPECT_EQ(countValues(costmap, kLethalObstacle), 1);
  EXPECT_EQ(countValues(costmap, kInscribedInflatedObstacle), 4);
}

// ---- obstacle_tests ----

TEST(ObstacleCompat, testRaytracing)
{
  LayeredCostmap layers("frame", false);
  addStaticLayer(layers);
  auto olayer = addObstacleLayer(layers);
  addObservation(*olayer, 0.0, 0.0, 0.5, 0, 0, 0.5);
  layers.updateMap(0, 0, 0);
  EXPECT_EQ(countValues(layers.costmap(), kLethalObstacle), 21);
}

TEST(ObstacleCompat, testRaytracing2)
{
  LayeredCostmap layers("frame", false);
  addStaticLayer(layers);
  auto olayer = addObstacleLayer(layers);
  layers.updateMap(0, 0, 0);
  const int obs_before = countValues(layers.costmap(), kLethalObstacle);
  EXPECT_EQ(obs_before, 20);
  addObservation(*olayer, 9.5, 9.5, 0.5, 0.5, 0.5, 0.5);
  layers.updateMap(0, 0, 0);
  const int obs_after = countValues(layers.costmap(), kLethalObstacle);
  EXPECT_EQ(obs_after, obs_before + 1);
  // lethal cells written straight into the layer's grid on the diagonal are cleared again by
  // the kept observation's ray in the next cycle
  for (int i = 0; i < olayer->own().sizeY(); ++i)
  {
    olayer->own().setCost(i, i, kLethalObstacle);
  }
  layers.updateMap(0, 0, 0);
  EXPECT_EQ(countValues(layers.costmap(), kLethalObstacle), obs_after);
  EXPECT_EQ(countValues(layers.costmap(), kFreeSpace), 79);
}

TEST(ObstacleCompat, testWaveInterference)
{
  LayeredCostmap layers("frame", true);
  layers.resizeMap(10, 10, 1.0, 0.0, 0.0);
  auto olayer = addObstacleLayer(layers);
  addObservation(*olayer, 3.0, 3.0, 1.0);
  addObservation(*olayer, 5.0, 5.0, 1.0);
  addObservation(*olayer, 7.0, 7.0, 1.0);
  layers.updateMap(0, 0, 0);
  EXPECT_EQ(countValues(layers.costmap(), kLethalObstacle), 3);
  EXPECT_EQ(countValues(layers.costmap(), kNoInformation), 92);
  EXPECT_EQ(countValues(layers.costmap(), kFreeSpace), 5);
}

TEST(ObstacleCompat, testZThreshold)
{
  LayeredCostmap layers("frame", true);
  layers.resizeMap(10, 10, 1.0, 0.0, 0.0);
  auto olayer = addObstacleLayer(layers);
  addObservation(*olayer, 0.0, 5.0, 0.4);
  addObservation(*olayer, 1.0, 5.0, 2.2);
  layers.updateMap(0, 0, 0);
  EXPECT_EQ(countValues(layers.costmap(), kLethalObstacle), 1);
}

TEST(ObstacleCompat, testDynamicObstacles)
{
  LayeredCostmap layers("frame", false);
  addStaticLayer(layers);
  auto olayer = addObstacleLayer(layers);
  addObservation(*olayer, 0.0, 0.0);
  addObservation(*olayer, 0.0, 0.0);
  addObservation(*olayer, 0.0, 0.0);
  layers.updateMap(0, 0, 0);
  EXPECT_EQ(countValues(layers.costmap(), kLethalObstacle), 21);
}

TEST(ObstacleCompat, testMultipleAdditions)
{
  LayeredCostmap layers("frame", false);
  addStaticLayer(layers);
  auto olayer = addObstacleLayer(layers);
  addObservation(*olayer, 9.5, 0.0);
  layers.updateMap(0, 0, 0);
  EXPECT_EQ(countValues(layers.costmap(), kLethalObstacle), 20);
}

// ---- static layer (static_tests' testStaticMap on the TenByTen map, and the parameters) ----

TEST(StaticCompat, testStaticMap)
{
  LayeredCostmap layers("frame", false);
  addStaticLayer(layers);
  layers.updateMap(0, 0, 0);
  const Costmap2D& map = layers.costmap();
  EXPECT_EQ(map.sizeX(), 10);
  EXPECT_EQ(map.sizeY(), 10);
  EXPECT_EQ(countValues(map, kLethalObstacle), 20);
  for (int y = 0; y < 10; ++y)
  {
    for (int x = 0; x < 10; ++x)
    {
      EXPECT_EQ(map.cost(x, y), kTenByTen[y][x] != 0 ? kLethalObstacle : kFreeSpace) << x << ", " << y;
    }
  }
  // row-major world -> index, and the middle of the cell for index -> world
  const std::vector<std::pair<std::pair<double, double>, std::size_t>> points = {
      {{0.0, 0.0}, 0}, {{0.0, 0.99}, 0}, {{0.0, 1.0}, 10}, {{1.0, 0.99}, 1}, {{9.99, 9.99}, 99}, {{8.2, 3.4}, 38}};
  for (const auto& p : points)
  {
    int mx = 0;
    int my = 0;
    ASSERT_TRUE(map.worldToMap(p.first.first, p.first.second, mx, my));
    EXPECT_EQ(map.index(mx, my), p.second);
  }
  double wx = 0.0;
  double wy = 0.0;
  map.mapToWorld(9, 9, wx, wy);
  EXPECT_DOUBLE_EQ(wx, 9.5);
  EXPECT_DOUBLE_EQ(wy, 9.5);
}

TEST(StaticCompat, useMaximumKeepsTheHigherCost)
{
  // use_maximum: the static layer takes the maximum with the layers below it instead of
  // overwriting them (costmap_2d's updateWithMax)
  for (const bool use_maximum : {false, true})
  {
    LayeredCostmap layers("frame", false);
    layers.resizeMap(10, 10, 1.0, 0.0, 0.0);
    auto olayer = addObstacleLayer(layers);
    ros::param::set(testNs() + "/static/use_maximum", use_maximum);
    addStaticLayer(layers);
    addObservation(*olayer, 5.0, 3.0, 1.0);  // a free cell of the static map
    layers.updateMap(0, 0, 0);
    EXPECT_EQ(layers.costmap().cost(5, 3), use_maximum ? kLethalObstacle : kFreeSpace) << use_maximum;
    EXPECT_EQ(layers.costmap().cost(7, 0), kLethalObstacle);
  }
}

TEST(StaticCompat, unknownCostValueAndTrackUnknown)
{
  ros::param::set(testNs() + "/static/unknown_cost_value", 0);  // a map whose 0 means unknown
  ros::param::set(testNs() + "/static/track_unknown_space", true);
  LayeredCostmap layers("frame", true);
  addStaticLayer(layers);
  layers.updateMap(0, 0, 0);
  EXPECT_EQ(countValues(layers.costmap(), kNoInformation), 80);
  EXPECT_EQ(countValues(layers.costmap(), kLethalObstacle), 20);
}

TEST(StaticCompat, nonTrinaryScale)
{
  // trinary_costmap false: value / lethal_cost_threshold * 254, truncated (costmap_2d's scale)
  ros::param::set(testNs() + "/static/trinary_costmap", false);
  LayeredCostmap layers("frame", false);
  auto layer = addStaticLayer(layers);
  OccupancyData map;
  map.width = 2;
  map.height = 1;
  map.resolution = 1.0;
  map.data = {50, 99};
  std::string error;
  ASSERT_TRUE(layer->setMap(map, error)) << error;
  layers.updateMap(0, 0, 0);
  EXPECT_EQ(layers.costmap().cost(0, 0), 127);
  EXPECT_EQ(layers.costmap().cost(1, 0), 251);
}

int main(int argc, char** argv)
{
  ros::init(argc, argv, "costmap_2d_compat");
  testing::InitGoogleTest(&argc, argv);
  ros::NodeHandle nh;  // keeps the node up for the layers' node handles
  return RUN_ALL_TESTS();
}
