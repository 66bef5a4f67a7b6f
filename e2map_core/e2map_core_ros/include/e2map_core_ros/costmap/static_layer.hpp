#pragma once
// Static layer (plugin "e2map_core/StaticLayer"): the occupancy map from a map_server YAML +
// image file (parameter map_file) or from a nav_msgs/OccupancyGrid topic (map_topic), with
// its map_msgs/OccupancyGridUpdate windows (<map_topic>_updates, subscribe_to_updates). It
// gives the master grid its geometry (not in a rolling window, where the map is sampled into
// the moving window) and overwrites the cells of its map, or keeps the maximum with
// use_maximum (costmap_2d's static layer plays the same role). Parameters and topics:
// e2map_core_ros/README.md.

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <dynamic_reconfigure/server.h>
#include <map_msgs/OccupancyGridUpdate.h>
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
  /// Re-sample the map into the moved master (rolling window).
  void onOriginChanged() override;

  /// Hand a map to the layer (used by the topic callback and by map_file loading); false
  /// with a message when it is malformed (size mismatch, bad resolution, rotated origin).
  bool setMap(const OccupancyData& map, std::string& error);
  /// Apply an update window of the map received before (subscribe_to_updates); false with a
  /// message when there is no map or the window does not fit in it (nothing changes then).
  bool applyUpdate(const map_msgs::OccupancyGridUpdate& update, std::string& error);

protected:
  void onInitialize() override;

private:
  void mapCallback(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void reconfigure(e2map_core_ros::StaticLayerConfig& config, uint32_t level);
  void fillGrid();
  bool sameGeometryAsMap(const Costmap2D& grid) const;

  std::mutex mutex_;
  OccupancyData map_;  // the last map
  bool have_map_ = false;
  bool map_pending_ = false;  // a new map waits for updateBounds
  bool redraw_ = false;       // redraw the whole extent (parameter change, reset)
  bool track_unknown_ = false;
  bool trinary_ = true;
  int lethal_threshold_ = 100;
  bool first_map_only_ = false;
  bool use_maximum_ = false;
  int unknown_cost_value_ = -1;
  Bounds update_dirty_;  // world box of the update windows since the last cycle
  std::string global_frame_;
  ros::Subscriber map_sub_;
  ros::Subscriber update_sub_;
  std::unique_ptr<dynamic_reconfigure::Server<e2map_core_ros::StaticLayerConfig>> dsrv_;
};

}  // namespace costmap
}  // namespace e2map
