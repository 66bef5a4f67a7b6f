#pragma once
// Static layer (plugin "e2map_core/StaticLayer"): the occupancy map from a map_server YAML +
// image file (parameter map_file) or from a nav_msgs/OccupancyGrid topic (map_topic). It
// gives the master grid its geometry and overwrites the cells of its map (costmap_2d's
// static layer plays the same role). Parameters and topics: e2map_core/README.md.

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <dynamic_reconfigure/server.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>

#include "e2map_core/costmap/grid_layer.hpp"
#include "e2map_core_ros/StaticLayerConfig.h"

namespace e2map
{
namespace costmap
{
/// An occupancy grid in nav_msgs/OccupancyGrid conventions (the static layer's map).
struct OccupancyData
{
  int width = 0;                  ///< cells
  int height = 0;                 ///< cells
  double resolution = 0.05;       ///< m / cell
  double origin_x = 0.0;          ///< m, lower-left corner of cell (0, 0)
  double origin_y = 0.0;          ///< m
  double origin_yaw = 0.0;        ///< rad (only 0 is supported by the costmap)
  std::vector<std::int8_t> data;  ///< row-major, 0..100 or -1
};

class StaticLayer : public GridLayer
{
public:
  StaticLayer() = default;
  ~StaticLayer() override;

  /// Apply a newly received map (resizing the master if its geometry differs) and report
  /// its whole extent dirty; otherwise nothing.
  void updateBounds(double robot_x, double robot_y, double robot_yaw, Bounds& bounds) override;
  /// Overwrite the master with the map inside the window (costmap_2d "use_maximum: false").
  void updateCosts(Costmap2D& master, const CellWindow& window) override;
  /// Re-fill the own grid from the last map at the new master geometry.
  void matchSize() override;
  /// Forget nothing (the map is static) but redraw it at the next cycle.
  void reset() override;

  /// Hand a map to the layer (used by the topic callback and by map_file loading); false
  /// with a message when it is malformed (size mismatch, bad resolution, rotated origin).
  bool setMap(const OccupancyData& map, std::string& error);

protected:
  void onInitialize() override;

private:
  void mapCallback(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void reconfigure(e2map_core_ros::StaticLayerConfig& config, uint32_t level);
  void fillGrid();

  std::mutex mutex_;
  OccupancyData map_;  // the last map
  bool have_map_ = false;
  bool map_pending_ = false;  // a new map waits for updateBounds
  bool redraw_ = false;       // redraw the whole extent (parameter change, reset)
  bool track_unknown_ = false;
  bool trinary_ = true;
  int lethal_threshold_ = 100;
  bool first_map_only_ = false;
  std::string global_frame_;
  ros::Subscriber map_sub_;
  std::unique_ptr<dynamic_reconfigure::Server<e2map_core_ros::StaticLayerConfig>> dsrv_;
};

}  // namespace costmap
}  // namespace e2map
