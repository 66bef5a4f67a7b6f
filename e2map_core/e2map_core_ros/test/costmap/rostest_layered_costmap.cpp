// rostest: a LayeredCostmapROS with static + emotion + inflation built from the parameter
// server (layered_costmap_test.yaml); the test plays e2map_server, publishing a cost map
// and an incremental update, and checks the master costs and the dirty windows.
#include <gtest/gtest.h>

#include <atomic>
#include <functional>
#include <memory>
#include <thread>

#include <dynamic_reconfigure/DoubleParameter.h>
#include <dynamic_reconfigure/Reconfigure.h>

#include <map_msgs/OccupancyGridUpdate.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>

#include "e2map_core_ros/costmap/layered_costmap_ros.hpp"

using namespace e2map::costmap;
using e2map::CellWindow;

namespace
{
// Spin and update until `done` holds (or 10 s pass); returns the last report that had a window.
bool spinUntil(LayeredCostmapROS& costmap, const std::function<bool(const UpdateReport&)>& done, UpdateReport& out)
{
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(10.0);
  while (ros::ok() && ros::WallTime::now() < end)
  {
    ros::spinOnce();
    const UpdateReport r = costmap.updateMap(0.5, 0.5, 0.0);
    if (!r.window.empty())
    {
      out = r;
    }
    if (done(r))
    {
      return true;
    }
    ros::WallDuration(0.01).sleep();
  }
  return false;
}

nav_msgs::OccupancyGrid costMap()
{
  nav_msgs::OccupancyGrid g;
  g.header.frame_id = "map";
  g.info.width = 20;
  g.info.height = 20;
  g.info.resolution = 0.05f;
  g.info.origin.orientation.w = 1.0;
  g.data.assign(400, 0);
  g.data[15 * 20 + 15] = 50;
  g.data[19 * 20 + 0] = -1;
  return g;
}

std::shared_ptr<Layer> findLayer(LayeredCostmapROS& costmap, const std::string& name)
{
  for (const auto& l : costmap.layeredCostmap().layers())
  {
    if (l->name() == name)
    {
      return l;
    }
  }
  return nullptr;
}
}  // namespace

/// The layered costmap of the StaticEmotionInflation scenario and the server topics it listens
/// to; the scenario runs in stages on the same costmap (each stage builds on the one before).
class StaticEmotionInflation : public ::testing::Test
{
protected:
  StaticEmotionInflation()
    : costmap_(ros::NodeHandle("~costmap"), &tf_)
    , map_pub_(nh_.advertise<nav_msgs::OccupancyGrid>("/e2map_server/cost_map", 1, true))
    , update_pub_(nh_.advertise<map_msgs::OccupancyGridUpdate>("/e2map_server/cost_map_updates", 5))
  {
  }

  /// Publishes an incremental update and waits for the costmap to apply it.
  void publishUpdate(int x, int y, int width, int height, const std::vector<int8_t>& data)
  {
    map_msgs::OccupancyGridUpdate up;
    up.header.frame_id = "map";
    up.x = x;
    up.y = y;
    up.width = width;
    up.height = height;
    up.data = data;
    update_pub_.publish(up);
    ASSERT_TRUE(spinUntil(
        costmap_, [&](const UpdateReport& r) { return !r.window.empty(); }, report_));
  }

  void startUp();
  void incrementalUpdate();
  void withoutInflation();
  void emotionWeightReconfigure();
  void malformedUpdateAndPublishedGrid();

  ros::NodeHandle nh_;
  tf2_ros::Buffer tf_;
  LayeredCostmapROS costmap_;
  ros::Publisher map_pub_;
  ros::Publisher update_pub_;
  UpdateReport report_;
};

void StaticEmotionInflation::startUp()
{
  EXPECT_TRUE(costmap_.errors().empty());
  ASSERT_EQ(costmap_.layeredCostmap().layers().size(), 3u);
  EXPECT_NEAR(costmap_.inscribedRadius(), 0.1, 1e-9);
  EXPECT_EQ(costmap_.globalFrame(), "map");
  // the static layer read its map_file at start-up: geometry from the file
  const Costmap2D& m = costmap_.costmap();
  EXPECT_EQ(m.sizeX(), 20);
  EXPECT_EQ(m.sizeY(), 20);
  EXPECT_FALSE(costmap_.isCurrent());  // no emotion map yet

  map_pub_.publish(costMap());
  ASSERT_TRUE(spinUntil(
      costmap_, [&](const UpdateReport& r) { return r.current; }, report_));
  EXPECT_TRUE(costmap_.isCurrent());
  // static obstacles (5,10), (6,10) and their inflation: r_ins = 0.1 m, r_inf = 0.2 m, k = 10
  EXPECT_EQ(m.cost(5, 10), kLethalObstacle);
  EXPECT_EQ(m.cost(6, 10), kLethalObstacle);
  EXPECT_EQ(m.cost(7, 10), kInscribedInflatedObstacle);  // 0.05 m
  EXPECT_EQ(m.cost(8, 10), kInscribedInflatedObstacle);  // 0.10 m
  EXPECT_EQ(m.cost(9, 10), 152);                         // 0.15 m: floor(252 exp(-0.5))
  EXPECT_EQ(m.cost(10, 10), 92);                         // 0.20 m: floor(252 exp(-1))
  EXPECT_EQ(m.cost(11, 10), 0);                          // beyond the inflation radius
  // emotion: round(50 * 252 / 99) = 127; unknown (-1) leaves the master untouched
  EXPECT_EQ(m.cost(15, 15), 127);
  EXPECT_EQ(m.cost(0, 19), 0);
  costmap_.takeChangedCells();
}

void StaticEmotionInflation::incrementalUpdate()
{
  // an incremental update of a 3 x 2 window at (12, 12)
  ASSERT_NO_FATAL_FAILURE(publishUpdate(12, 12, 3, 2, {99, 100, 20, 0, 0, 50}));
  const Costmap2D& m = costmap_.costmap();
  // dirty: exactly the update window grown by the inflation radius (4 cells)
  EXPECT_EQ(report_.window, (CellWindow{8, 8, 19, 18}));
  EXPECT_EQ(m.cost(13, 12), kLethalObstacle);             // server 100
  EXPECT_EQ(m.cost(12, 12), kInscribedInflatedObstacle);  // 252 from 99, inscribed wins
  EXPECT_EQ(m.cost(12, 13), kInscribedInflatedObstacle);  // 0.071 m from the new obstacle
  EXPECT_EQ(m.cost(16, 12), 152);                         // 0.15 m
  EXPECT_EQ(m.cost(17, 12), 92);                          // 0.20 m
  EXPECT_EQ(m.cost(18, 12), 0);
  EXPECT_EQ(m.cost(15, 15), 127);  // outside the update window, unchanged
  const std::vector<std::size_t> changed = costmap_.takeChangedCells();
  ASSERT_FALSE(changed.empty());
  for (std::size_t i : changed)
  {
    int x;
    int y;
    m.indexToCells(i, x, y);
    EXPECT_TRUE(report_.window.contains(x, y)) << x << " " << y;
  }
}

void StaticEmotionInflation::withoutInflation()
{
  // without inflation the dirty window is the update window itself
  std::shared_ptr<Layer> inflation = findLayer(costmap_, "inflation_layer");
  ASSERT_TRUE(inflation != nullptr);
  inflation->setEnabled(false);
  costmap_.updateMap(0.5, 0.5, 0.0);  // full redraw after the switch
  const Costmap2D& m = costmap_.costmap();
  EXPECT_EQ(m.cost(9, 10), 0);
  ASSERT_NO_FATAL_FAILURE(publishUpdate(2, 3, 2, 1, {10, 99}));
  EXPECT_EQ(report_.window, (CellWindow{2, 3, 4, 4}));
  EXPECT_EQ(report_.changed_cells, 2u);
  EXPECT_EQ(m.cost(2, 3), 25);  // round(10 * 252 / 99)
  EXPECT_EQ(m.cost(3, 3), kMaxNonObstacle);
}

void StaticEmotionInflation::emotionWeightReconfigure()
{
  // dynamic_reconfigure: the emotion weight through the layer's set_parameters service
  // (called from another thread while this one spins the callbacks)
  dynamic_reconfigure::Reconfigure srv;
  dynamic_reconfigure::DoubleParameter weight;
  weight.name = "weight";
  weight.value = 0.5;
  srv.request.config.doubles.push_back(weight);
  std::atomic<bool> called{false};
  bool call_ok = false;
  std::thread caller([&]() {
    call_ok = ros::service::call("/costmap_test/costmap/emotion_layer/set_parameters", srv);
    called = true;
  });
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(10.0);
  while (!called && ros::WallTime::now() < end)
  {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
  }
  caller.join();
  ASSERT_TRUE(call_ok);
  report_ = costmap_.updateMap(0.5, 0.5, 0.0);
  const Costmap2D& m = costmap_.costmap();
  EXPECT_EQ(report_.window, m.fullWindow());   // the whole emotion map is redrawn
  EXPECT_EQ(m.cost(15, 15), 64);               // round(50 * 252 / 99 * 0.5)
  EXPECT_EQ(m.cost(3, 3), 126);                // round(99 * 252 / 99 * 0.5)
  EXPECT_EQ(m.cost(13, 12), kLethalObstacle);  // 100 stays lethal
}

void StaticEmotionInflation::malformedUpdateAndPublishedGrid()
{
  // a malformed update (outside the map) changes nothing
  map_msgs::OccupancyGridUpdate up;
  up.header.frame_id = "map";
  up.x = 19;
  up.y = 3;
  up.width = 2;
  up.height = 1;
  up.data = {99, 99};
  update_pub_.publish(up);
  ros::WallDuration(0.2).sleep();
  ros::spinOnce();
  EXPECT_TRUE(costmap_.updateMap(0.5, 0.5, 0.0).window.empty());

  // the published costmap (scaled to 0..100)
  EXPECT_EQ(LayeredCostmapROS::costToOccupancy(kLethalObstacle), 100);
  EXPECT_EQ(LayeredCostmapROS::costToOccupancy(kNoInformation), -1);
  EXPECT_EQ(LayeredCostmapROS::costToOccupancy(kMaxNonObstacle), 98);
  nav_msgs::OccupancyGrid grid;
  costmap_.toOccupancyGrid(grid);
  EXPECT_EQ(grid.info.width, 20u);
  EXPECT_EQ(grid.data[12 * 20 + 13], 100);

  // reset_layers (clear_costmaps) keeps the static and the emotion map: the same costs after the redraw
  const std::vector<std::uint8_t> before = costmap_.costmap().cells();
  costmap_.resetLayers();
  EXPECT_EQ(costmap_.updateMap(0.5, 0.5, 0.0).window, costmap_.costmap().fullWindow());
  EXPECT_EQ(costmap_.costmap().cells(), before);
  EXPECT_EQ(costmap_.costmap().cost(15, 15), 64);
}

TEST_F(StaticEmotionInflation, StaticEmotionInflation)
{
  ASSERT_NO_FATAL_FAILURE(startUp());
  ASSERT_NO_FATAL_FAILURE(incrementalUpdate());
  ASSERT_NO_FATAL_FAILURE(withoutInflation());
  ASSERT_NO_FATAL_FAILURE(emotionWeightReconfigure());
  malformedUpdateAndPublishedGrid();
}

TEST(LayeredCostmapROS, UnknownPluginIsReportedAndSkipped)
{
  ros::NodeHandle nh("~bad");
  XmlRpc::XmlRpcValue plugins;
  plugins.setSize(1);
  plugins[0]["name"] = std::string("nope");
  plugins[0]["type"] = std::string("e2map_core/NoSuchLayer");
  nh.setParam("plugins", plugins);
  nh.setParam("width", 10);
  nh.setParam("height", 10);
  LayeredCostmapROS costmap(nh, nullptr);
  EXPECT_EQ(costmap.layeredCostmap().layers().size(), 0u);
  ASSERT_EQ(costmap.errors().size(), 1u);
  EXPECT_NE(costmap.errors()[0].find("NoSuchLayer"), std::string::npos);
  UpdateReport r;
  std::string error;
  EXPECT_FALSE(costmap.updateMap(r, error));  // no tf buffer: a clear error
  EXPECT_FALSE(error.empty());
}

TEST(LayeredCostmapROS, StaticLayerFromTopicSetsTheGeometry)
{
  ros::NodeHandle nh("~topic");
  XmlRpc::XmlRpcValue plugins;
  plugins.setSize(1);
  plugins[0]["name"] = std::string("static_layer");
  plugins[0]["type"] = std::string("e2map_core/StaticLayer");
  nh.setParam("plugins", plugins);
  nh.setParam("track_unknown_space", true);
  nh.setParam("static_layer/map_topic", std::string("/test_map"));
  tf2_ros::Buffer tf;
  LayeredCostmapROS costmap(nh, &tf);
  ASSERT_TRUE(costmap.errors().empty());
  EXPECT_FALSE(costmap.layeredCostmap().isSizeSet());

  ros::NodeHandle gnh;
  ros::Publisher pub = gnh.advertise<nav_msgs::OccupancyGrid>("/test_map", 1, true);
  nav_msgs::OccupancyGrid g;
  g.header.frame_id = "map";
  g.info.width = 10;
  g.info.height = 8;
  g.info.resolution = 0.1f;
  g.info.origin.position.x = -0.5;
  g.info.origin.position.y = -0.4;
  g.info.origin.orientation.w = 1.0;
  g.data.assign(80, 0);
  g.data[2 * 10 + 3] = 100;
  g.data[7 * 10 + 9] = -1;
  g.data[5 * 10 + 5] = 50;  // trinary: free
  pub.publish(g);
  UpdateReport report;
  ASSERT_TRUE(spinUntil(
      costmap, [&](const UpdateReport& r) { return r.current; }, report));
  const Costmap2D& m = costmap.costmap();
  EXPECT_TRUE(report.resized);
  EXPECT_EQ(m.sizeX(), 10);
  EXPECT_EQ(m.sizeY(), 8);
  EXPECT_NEAR(m.resolution(), 0.1, 1e-6);
  EXPECT_NEAR(m.originX(), -0.5, 1e-9);
  EXPECT_EQ(m.cost(3, 2), kLethalObstacle);
  EXPECT_EQ(m.cost(9, 7), kNoInformation);  // track_unknown_space
  EXPECT_EQ(m.cost(5, 5), kFreeSpace);
  int ix;
  int iy;
  ASSERT_TRUE(m.worldToMap(-0.15, -0.15, ix, iy));
  EXPECT_EQ(ix, 3);
  EXPECT_EQ(iy, 2);

  // the same geometry published again with a new obstacle (e2map_server after merging a novel
  // object into its map) is taken up without a resize
  g.data[4 * 10 + 6] = 100;
  pub.publish(g);
  ASSERT_TRUE(spinUntil(
      costmap, [&](const UpdateReport&) { return m.cost(6, 4) == kLethalObstacle; }, report));
  EXPECT_EQ(m.sizeX(), 10);
  EXPECT_EQ(m.cost(3, 2), kLethalObstacle);

  // a map whose data do not match its size is refused
  g.data.resize(79);
  pub.publish(g);
  ros::WallDuration(0.2).sleep();
  ros::spinOnce();
  EXPECT_TRUE(costmap.updateMap(0.0, 0.0, 0.0).window.empty());
  EXPECT_EQ(m.sizeX(), 10);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "costmap_test");
  return RUN_ALL_TESTS();
}
