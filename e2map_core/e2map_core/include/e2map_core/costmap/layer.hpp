#pragma once
// Base class of the layer plugins of the layered costmap, in the shape of costmap_2d's
// Layer (Lu, Hershberger and Smart, "Layered Costmaps for Context-Sensitive Navigation",
// IROS 2014). Plugins are loaded with pluginlib (base class "e2map::costmap::Layer",
// package "e2map_core", see layer_plugins.xml).
//
// The update cycle, driven by LayeredCostmap::updateMap:
//  1. updateBounds(robot pose, bounds): every enabled layer folds in the data that arrived
//     since the last cycle and grows `bounds` by the world region it changed (and only by
//     that); layers that depend on their neighbourhood (inflation) grow it further.
//  2. the master grid is reset to its default value inside the dirty window;
//  3. updateCosts(master, window): every enabled layer writes its costs into that window,
//     in the order of the plugin list.
//
// This header is ROS-free: the ROS layers create their ros::NodeHandle from ns().

#include <atomic>
#include <string>

#include "e2map_core/costmap/costmap_2d.hpp"

namespace tf2_ros
{
class Buffer;
}

namespace e2map
{
namespace costmap
{
class LayeredCostmap;

class Layer
{
public:
  Layer() = default;
  virtual ~Layer() = default;
  Layer(const Layer&) = delete;
  Layer& operator=(const Layer&) = delete;

  /// Attach the layer to its costmap and call onInitialize(), then matchSize() when the
  /// master already has a size. `name` is the plugin name from the YAML list, `ns` the
  /// fully resolved parameter namespace of the layer (e.g. "/e2map_navigation/costmap/
  /// emotion_layer"; empty outside ROS), `tf` may be null for layers that need no tf.
  void initialize(LayeredCostmap* parent, const std::string& name, const std::string& ns, tf2_ros::Buffer* tf);

  /// Fold in new data and grow `bounds` (world, metres, global frame) by the region whose
  /// costs changed since the last call. Called only while the layer is enabled.
  virtual void updateBounds(double robot_x, double robot_y, double robot_yaw, Bounds& bounds) = 0;

  /// Write this layer's costs into `master` inside `window` (already clipped to the grid).
  virtual void updateCosts(Costmap2D& master, const CellWindow& window) = 0;

  /// The master grid changed geometry: re-size the layer's own data to match.
  virtual void matchSize() {}

  /// The master grid moved its origin (rolling window; same size and resolution): move the
  /// layer's own data with it. The whole map is redrawn afterwards.
  virtual void onOriginChanged() {}

  /// Drop all data the layer collected (it becomes not current until new data arrives).
  virtual void reset() {}

  /// The robot footprint changed (LayeredCostmap::setFootprint).
  virtual void onFootprintChanged() {}

  /// True when the layer's data are up to date (e.g. a map was received).
  virtual bool isCurrent() const { return current_; }

  /// Enable or disable the layer (the dynamic_reconfigure parameter "enabled"; thread-safe). A change
  /// makes the next updateMap redraw the whole map, so that the layer's costs appear or
  /// disappear everywhere.
  void setEnabled(bool enabled);
  /// True while the layer takes part in the update cycle.
  bool isEnabled() const { return enabled_.load(); }
  /// True once after each setEnabled() that changed the state (used by LayeredCostmap).
  bool takeEnabledChange();

  /// The plugin name from the YAML list.
  const std::string& name() const { return name_; }
  /// The fully resolved parameter namespace given to initialize().
  const std::string& ns() const { return ns_; }

protected:
  /// Hook for the plugin: read parameters, subscribe, allocate (called by initialize()).
  virtual void onInitialize() {}

  LayeredCostmap* layered_costmap_ = nullptr;  ///< owner, not owned
  tf2_ros::Buffer* tf_ = nullptr;              ///< not owned, may be null
  bool current_ = false;                       ///< see isCurrent()

private:
  std::string name_;
  std::string ns_;
  std::atomic<bool> enabled_{true};
  std::atomic<bool> enabled_changed_{false};
};

}  // namespace costmap
}  // namespace e2map
