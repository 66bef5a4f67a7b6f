#pragma once
// Emotion layer (plugin "e2map_core/EmotionLayer"), the costmap-layer style emotion plugin
// of E2Map (Kim et al., "E2Map: Experience-and-Emotion Map for Self-Reflective Robot
// Navigation with Language Models", 2024, Sec. III-C: navigation with emotion as cost).
// Subscribes the e2map_server cost map (nav_msgs/OccupancyGrid, 0..99 emotion cost, 100
// occupied, -1 unknown) and its incremental updates (map_msgs/OccupancyGridUpdate); maps
// each value with emotionToCost (cost_conversion.hpp) and combines by maximum. Only the
// window of an update is reported dirty. Every accepted message calls
// LayeredCostmap::notifyNewData, so that the owner (e2map_navigation) can update its costmap
// and replan at once. Parameters and topics: e2map_core/README.md.

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <dynamic_reconfigure/server.h>
#include <map_msgs/OccupancyGridUpdate.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>

#include "e2map_core/costmap/grid_layer.hpp"
#include "e2map_core_ros/EmotionLayerConfig.h"

namespace e2map
{
namespace costmap
{
class EmotionLayer : public GridLayer
{
public:
  EmotionLayer() = default;
  ~EmotionLayer() override;

  /// Report the world box of the data received since the last cycle: the whole emotion map
  /// after a full cost map (or a parameter change), only the update windows otherwise.
  void updateBounds(double robot_x, double robot_y, double robot_yaw, Bounds& bounds) override;
  /// Combine the emotion costs into the master by maximum inside the window.
  void updateCosts(Costmap2D& master, const CellWindow& window) override;
  /// Re-project the emotion map onto the new master geometry.
  void matchSize() override;
  /// Re-project the emotion map onto the moved master (rolling window).
  void onOriginChanged() override { matchSize(); }
  /// Keep the emotion map (the robot's experience, not sensor data) and redraw it.
  void reset() override;

  /// Apply a full cost map; false with a message when malformed (nothing changes then).
  bool setCostMap(const nav_msgs::OccupancyGrid& msg, std::string& error);
  /// Apply an update window; false with a message when malformed or outside the map
  /// received before (nothing changes then).
  bool applyUpdate(const map_msgs::OccupancyGridUpdate& msg, std::string& error);

protected:
  void onInitialize() override;

private:
  void reconfigure(e2map_core_ros::EmotionLayerConfig& config, uint32_t level);
  // Recompute the own grid cells covered by the emotion window [x0,x1) x [y0,y1) (emotion
  // cells); grows dirty_ by their world box.
  void project(int x0, int y0, int x1, int y1);
  // Grows dirty_ by the world box of the current map (caller holds mutex_).
  void dirtyMapExtent();

  std::mutex mutex_;
  // the last emotion map: its geometry (the emotion grid's, not the costmap's) and values
  GridGeometry map_geometry_;
  std::vector<std::int8_t> values_;
  bool have_map_ = false;
  Bounds dirty_;
  double weight_ = 1.0;
  bool track_unknown_ = false;
  std::string global_frame_;
  ros::Subscriber map_sub_;
  ros::Subscriber update_sub_;
  std::unique_ptr<dynamic_reconfigure::Server<e2map_core_ros::EmotionLayerConfig>> dsrv_;
};

}  // namespace costmap
}  // namespace e2map
