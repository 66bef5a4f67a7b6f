// Layer behaviour beside the compatibility suite (same binary, layers made directly): the
// static layer's update windows (subscribe_to_updates) and the voxel layer's columns.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include <map_msgs/OccupancyGridUpdate.h>
#include <ros/ros.h>

#include "e2map_core/costmap/layered_costmap.hpp"
#include "e2map_core_ros/costmap/static_layer.hpp"
#include "e2map_core_ros/costmap/voxel_layer.hpp"

using namespace e2map::costmap;

TEST(StaticLayerUpdates, AnUpdateWindowChangesOnlyItsCells)
{
  LayeredCostmap layers("map", false);
  auto layer = std::make_shared<StaticLayer>();
  layers.addLayer(layer);
  layer->initialize(&layers, "static", "/layers/updates/static", nullptr);
  OccupancyData map;
  map.width = 10;
  map.height = 8;
  map.resolution = 0.1;
  map.data.assign(80, 0);
  std::string error;
  ASSERT_TRUE(layer->setMap(map, error)) << error;
  layers.updateMap(0, 0, 0);
  map_msgs::OccupancyGridUpdate update;
  update.x = 3;
  update.y = 2;
  update.width = 2;
  update.height = 1;
  update.data = {100, -1};
  ASSERT_TRUE(layer->applyUpdate(update, error)) << error;
  const UpdateReport report = layers.updateMap(0, 0, 0);
  EXPECT_EQ(layers.costmap().cost(3, 2), kLethalObstacle);
  EXPECT_EQ(layers.costmap().cost(4, 2), kFreeSpace);  // unknown, not tracked
  EXPECT_EQ(report.window.min_x, 3);
  EXPECT_EQ(report.window.max_x, 5);
  EXPECT_EQ(report.window.min_y, 2);
  EXPECT_EQ(report.window.max_y, 3);
  update.x = 9;  // does not fit in the 10 columns
  EXPECT_FALSE(layer->applyUpdate(update, error));
  EXPECT_NE(error.find("does not fit"), std::string::npos) << error;
}

TEST(VoxelLayer, ColumnsMarkAndClear)
{
  ros::param::set("/layers/voxel/voxels/z_voxels", 4);
  ros::param::set("/layers/voxel/voxels/z_resolution", 0.5);
  ros::param::set("/layers/voxel/voxels/unknown_threshold", 4);
  LayeredCostmap layers("map", false);
  layers.resizeMap(20, 20, 0.1, 0.0, 0.0);
  auto layer = std::make_shared<VoxelLayer>();
  layers.addLayer(layer);
  layer->initialize(&layers, "voxels", "/layers/voxel/voxels", nullptr);
  EXPECT_EQ(layer->voxels().config().z_voxels, 4);
  Observation o;
  o.origin = Point3{0.05, 1.05, 0.3};
  o.points = {Point3{1.55, 1.05, 1.2}};  // voxel 2 (1.0 .. 1.5 m) of column (15, 10)
  o.obstacle_range = 5.0;
  o.raytrace_range = 5.0;
  o.max_obstacle_height = 3.0;
  layer->addObservation(o);
  layers.updateMap(5.0, 5.0, 0.0);  // footprint far away
  EXPECT_EQ(layers.costmap().cost(15, 10), kLethalObstacle);
  EXPECT_EQ(layer->voxels().marked(15, 10), 1u << 2);
  // a ray through the voxel (same height band) to a farther point clears it
  o.points = {Point3{1.95, 1.05, 1.2 + 0.4 * 0.9 / 1.5}};
  layer->addObservation(o);
  layers.updateMap(5.0, 5.0, 0.0);
  EXPECT_EQ(layer->voxels().marked(15, 10), 0u);
  EXPECT_EQ(layers.costmap().cost(15, 10), kFreeSpace);
  EXPECT_EQ(layers.costmap().cost(19, 10), kLethalObstacle);
}
