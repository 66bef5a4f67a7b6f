#pragma once
// ROS shell of the layered costmap, the counterpart of costmap_2d's Costmap2DROS: reads the
// parameters of a namespace (e.g. "~costmap"), loads the layers of the YAML list
//   plugins: [{name: static_layer, type: "e2map_core/StaticLayer"}, ...]
// with pluginlib (base class e2map::costmap::Layer), and runs the update cycle at a robot
// pose given by the caller or looked up in tf2. It creates no thread and no timer: the
// owner (the e2map_navigation node) calls updateMap() in its loop and spins the callbacks.
//
// Parameters (in the namespace): global_frame ("map"), robot_base_frame ("base_link"),
// transform_tolerance (0.3 s), track_unknown_space (false), footprint ([[x, y], ...], m) or
// robot_radius (0.18 m), width / height (cells) + resolution (m) + origin_x / origin_y (m)
// for a map without a static layer (0 = wait for the static layer), publish_costmap (true),
// plugins (list). Published (by publish(), only when changed): costmap
// (nav_msgs/OccupancyGrid, latched, the master scaled to 0..100 / -1) in the namespace.

#include <memory>
#include <string>
#include <vector>

#include <nav_msgs/OccupancyGrid.h>
#include <pluginlib/class_loader.hpp>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>

#include "e2map_core/costmap/layered_costmap.hpp"

namespace e2map
{
namespace costmap
{
class LayeredCostmapROS
{
public:
  /// Read the parameters of `nh`'s namespace and load and initialize the layers. `tf` may
  /// be null only when no layer needs tf and updateMap() is always given the pose. Layers
  /// that fail to load are skipped and listed in errors().
  LayeredCostmapROS(const ros::NodeHandle& nh, tf2_ros::Buffer* tf);
  ~LayeredCostmapROS();
  LayeredCostmapROS(const LayeredCostmapROS&) = delete;
  LayeredCostmapROS& operator=(const LayeredCostmapROS&) = delete;

  /// One update cycle at a robot pose in the global frame (m, rad); see LayeredCostmap.
  UpdateReport updateMap(double robot_x, double robot_y, double robot_yaw);
  /// One update cycle at the robot pose from tf (global_frame <- robot_base_frame). Returns
  /// false (and updates nothing) with a message when the transform is missing or older
  /// than transform_tolerance.
  bool updateMap(UpdateReport& report, std::string& error);
  /// Robot pose in the global frame from tf (m, rad); false with a message on failure.
  bool getRobotPose(double& x, double& y, double& yaw, std::string& error) const;

  /// Publish the master grid on <ns>/costmap (latched) when it changed since the last
  /// publication (call after updateMap).
  void publish();

  /// The ROS-free core (layers, master grid, changed cells, footprint).
  LayeredCostmap& layeredCostmap() { return *layered_; }
  /// The ROS-free core.
  const LayeredCostmap& layeredCostmap() const { return *layered_; }
  /// The master grid (hold mutex() while reading it from another thread).
  const Costmap2D& costmap() const { return layered_->costmap(); }
  /// Lock of the master grid / update cycle.
  std::recursive_mutex& mutex() const { return layered_->mutex(); }
  /// True once the master has a size and every enabled layer is current.
  bool isCurrent() const { return layered_->isSizeSet() && layered_->isCurrent(); }
  /// Master cells changed since the previous call (see LayeredCostmap::takeChangedCells).
  std::vector<std::size_t> takeChangedCells(bool* resized = nullptr) { return layered_->takeChangedCells(resized); }
  /// Frame of the master grid.
  const std::string& globalFrame() const { return layered_->globalFrame(); }
  /// Frame of the robot.
  const std::string& robotBaseFrame() const { return robot_base_frame_; }
  /// Robot footprint (robot frame, m).
  const std::vector<FootprintPoint>& footprint() const { return layered_->footprint(); }
  /// Inscribed radius of the footprint, m.
  double inscribedRadius() const { return layered_->inscribedRadius(); }
  /// Circumscribed radius of the footprint, m.
  double circumscribedRadius() const { return layered_->circumscribedRadius(); }
  /// Layers that could not be loaded, one message each.
  const std::vector<std::string>& errors() const { return errors_; }
  /// The parameter namespace (fully resolved).
  const std::string& ns() const { return ns_; }

  /// Master cost to OccupancyGrid value (0 -> 0, 1..252 -> 1..98, 253 -> 99, 254 -> 100, 255 -> -1).
  static std::int8_t costToOccupancy(std::uint8_t cost);
  /// The master grid as a nav_msgs/OccupancyGrid (frame global_frame, stamp now).
  void toOccupancyGrid(nav_msgs::OccupancyGrid& msg) const;

private:
  void loadFootprint();
  void loadPlugins();

  ros::NodeHandle nh_;
  std::string ns_;
  tf2_ros::Buffer* tf_;
  std::string robot_base_frame_;
  double transform_tolerance_ = 0.3;
  bool publish_costmap_ = true;
  bool unpublished_ = false;  // the master changed since the last publish()
  std::vector<std::string> errors_;
  // the loader must outlive the layers it created: declared before layered_
  std::unique_ptr<pluginlib::ClassLoader<Layer>> loader_;
  std::unique_ptr<LayeredCostmap> layered_;
  ros::Publisher costmap_pub_;
};

}  // namespace costmap
}  // namespace e2map
