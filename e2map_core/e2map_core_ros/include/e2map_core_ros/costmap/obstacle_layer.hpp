#pragma once
// Obstacle layer (plugin "e2map_core/ObstacleLayer"): marks and clears obstacles seen by
// sensor_msgs/LaserScan and sensor_msgs/PointCloud2 sources, transformed into the global
// frame with tf2, by Bresenham ray tracing (raytrace.hpp), like costmap_2d's obstacle
// layer. Off in the E2Map configuration (the paper plans on the static + emotion map).
// Parameters and topics: e2map_core/README.md.

#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <dynamic_reconfigure/server.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>

#include "e2map_core/costmap/grid_layer.hpp"
#include "e2map_core/costmap/raytrace.hpp"
#include "e2map_core_ros/ObstacleLayerConfig.h"

namespace e2map
{
namespace costmap
{
class ObstacleLayer : public GridLayer
{
public:
  ObstacleLayer() = default;
  ~ObstacleLayer() override;

  /// Apply the observations received since the last cycle (clear, then mark) and grow the
  /// bounds by the cells whose value changed.
  void updateBounds(double robot_x, double robot_y, double robot_yaw, Bounds& bounds) override;
  /// Combine into the master (combination_method: 0 overwrite, 1 maximum).
  void updateCosts(Costmap2D& master, const CellWindow& window) override;
  /// Clear every obstacle (the own grid becomes unknown) and redraw.
  void reset() override;
  /// False when a source with expected_update_rate > 0 has not delivered in time.
  bool isCurrent() const override;
  /// Re-size the own grid (unknown everywhere) and redraw.
  void matchSize() override;

  /// Queue an observation already in the global frame (used by the sensor callbacks).
  void addObservation(const Observation& observation);

protected:
  void onInitialize() override;

private:
  /// One configured sensor source.
  struct Source
  {
    std::string name;
    std::string topic;
    std::string data_type;  // "LaserScan" or "PointCloud2"
    std::string sensor_frame;
    bool inf_is_valid = false;
    Observation settings;  // marking, clearing, ranges, heights of this source (no points)
    double expected_update_rate = 0.0;
    ros::Time last_update;
    ros::Subscriber sub;
  };

  void scanCallback(const sensor_msgs::LaserScan::ConstPtr& msg, std::size_t source);
  void cloudCallback(const sensor_msgs::PointCloud2::ConstPtr& msg, std::size_t source);
  void reconfigure(e2map_core_ros::ObstacleLayerConfig& config, uint32_t level);
  // append to pending_ (mutex_ held); drops data while disabled and keeps the newest kMaxPending
  void queue(Observation observation);

  static constexpr std::size_t kMaxPending = 100;

  mutable std::mutex mutex_;
  std::vector<std::unique_ptr<Source>> sources_;
  std::deque<Observation> pending_;
  bool redraw_ = false;
  int combination_method_ = 1;
  double transform_tolerance_ = 0.3;
  std::string global_frame_;
  std::unique_ptr<dynamic_reconfigure::Server<e2map_core_ros::ObstacleLayerConfig>> dsrv_;
};

}  // namespace costmap
}  // namespace e2map
