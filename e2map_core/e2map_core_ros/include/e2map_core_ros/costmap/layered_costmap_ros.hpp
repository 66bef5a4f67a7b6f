#pragma once
// ROS shell of the layered costmap, the counterpart of costmap_2d's Costmap2DROS: reads the
// parameters of a namespace (e.g. "~costmap"), loads the layers of the YAML list
//   plugins: [{name: static_layer, type: "e2map_core/StaticLayer"}, ...]
// with pluginlib (base class e2map::costmap::Layer), and runs the update cycle at a robot
// pose given by the caller or looked up in tf2. By default it creates no thread: the owner
// (the e2map_navigation node) calls updateMap() in its loop and spins the callbacks;
// startUpdateThread() runs costmap_2d's map update loop (update_frequency, publish_frequency)
// instead (e2map_costmap_node).
//
// Parameters (in the namespace; costmap_2d's names, e2map_core_ros/README.md has the table):
// global_frame, robot_base_frame, transform_tolerance, track_unknown_space, footprint (list or
// string) / robot_radius + footprint_padding (searched upwards), width / height (m) +
// resolution + origin_x / origin_y, rolling_window, update_frequency, publish_frequency,
// publish_costmap, footprint_topic, published_footprint_topic, plugins. Topics: costmap
// (nav_msgs/OccupancyGrid, latched), costmap_updates (map_msgs/OccupancyGridUpdate), the
// oriented footprint (geometry_msgs/PolygonStamped); subscribed: footprint
// (geometry_msgs/Polygon, unpadded). Services: reset_layers and <layer>/reset (std_srvs/Empty).

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <geometry_msgs/Polygon.h>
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
  /// that fail to load are skipped and listed in errors(). Throws std::invalid_argument, with
  /// the parameter and its value, for a footprint that is not a polygon or a bad padding.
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

  /// Publish the master grid when it changed since the last publication (call after
  /// updateMap): the whole grid on <ns>/costmap (latched) after a geometry change (and on the
  /// first call), else only the changed window on <ns>/costmap_updates and the whole grid on
  /// costmap. With publish_frequency > 0, at most that often (the changes accumulate).
  void publish();

  /// Run costmap_2d's map update loop in a thread: updateMap() at the tf pose every
  /// 1 / update_frequency s and publish(); nothing when update_frequency is 0. Stopped by
  /// stopUpdateThread() or the destructor.
  void startUpdateThread();
  /// Stop the update thread (if any) and wait for it.
  void stopUpdateThread();
  /// Drop the data of every layer and redraw (the reset_layers service, move_base's clear_costmaps).
  void resetLayers();
  /// Replace the footprint (robot frame, m, before footprint_padding, which is applied);
  /// false with the reason when it is not a polygon (the footprint topic uses it).
  bool setUnpaddedFootprint(const std::vector<FootprintPoint>& footprint, std::string& error);
  /// The footprint before padding.
  std::vector<FootprintPoint> unpaddedFootprint() const;
  /// footprint_padding, m.
  double footprintPadding() const { return footprint_padding_; }
  /// True for a rolling-window costmap.
  bool rollingWindow() const { return layered_->rollingWindow(); }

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
  void loadGeometry();
  void loadPlugins();
  void advertiseServices();
  void footprintCallback(const geometry_msgs::Polygon::ConstPtr& msg);
  void publishFootprint(double x, double y, double yaw);
  void updateLoop();

  ros::NodeHandle nh_;
  std::string ns_;
  tf2_ros::Buffer* tf_;
  std::string robot_base_frame_;
  double transform_tolerance_ = 0.3;
  bool publish_costmap_ = true;
  bool unpublished_ = false;   // the master changed since the last publish()
  bool publish_full_ = true;   // the next publish() sends the whole grid (geometry changed)
  CellWindow publish_window_;  // cells changed since the last publish()
  double update_frequency_ = 5.0;
  double publish_frequency_ = 0.0;
  ros::WallTime last_publish_;
  std::vector<FootprintPoint> unpadded_footprint_;
  double footprint_padding_ = 0.0;
  std::thread update_thread_;
  std::atomic<bool> stop_thread_{false};
  std::vector<std::string> errors_;
  // the loader must outlive the layers it created: declared before layered_
  std::unique_ptr<pluginlib::ClassLoader<Layer>> loader_;
  std::unique_ptr<LayeredCostmap> layered_;
  ros::Publisher costmap_pub_;
  ros::Publisher updates_pub_;
  ros::Publisher footprint_pub_;
  ros::Subscriber footprint_sub_;
  std::vector<ros::ServiceServer> services_;
};

}  // namespace costmap
}  // namespace e2map
