#pragma once
// Obstacle layer (plugin "e2map_core/ObstacleLayer"): marks and clears obstacles seen by
// sensor_msgs/LaserScan and sensor_msgs/PointCloud2 sources, transformed into the global
// frame with tf2, by Bresenham ray tracing (raytrace.hpp), like costmap_2d's obstacle
// layer: each source keeps its observations for observation_persistence seconds (0: the
// newest only) and all kept observations are re-applied every cycle (clearing, then marking);
// the robot footprint is cleared (footprint_clearing_enabled). Off in the E2Map global
// configuration (the paper plans on the static + emotion map); the local costmap uses it.
// Parameters and topics: e2map_core_ros/README.md.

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

  /// Re-apply the kept observations and the ones received since the last cycle (all clearing,
  /// then all marking), clear the footprint at the robot pose, and grow the bounds by the cells
  /// whose value changed.
  void updateBounds(double robot_x, double robot_y, double robot_yaw, Bounds& bounds) override;
  /// Combine into the master (combination_method: 0 overwrite, 1 maximum, 2 addition, 99 nothing).
  void updateCosts(Costmap2D& master, const CellWindow& window) override;
  /// Clear every obstacle and every kept observation (the own grid becomes unknown) and redraw.
  void reset() override;
  /// Move the own grid with the master (rolling window).
  void onOriginChanged() override;
  /// False when a source with expected_update_rate > 0 has not delivered in time.
  bool isCurrent() const override;
  /// Re-size the own grid (unknown everywhere) and redraw.
  void matchSize() override;

  /// Queue an observation already in the global frame, applied at the next cycle only.
  void addObservation(const Observation& observation);
  /// Keep an observation (global frame) until reset(), re-applied every cycle (costmap_2d's
  /// addStaticObservation).
  void addStaticObservation(const Observation& observation);

protected:
  void onInitialize() override;
  /// Apply one cycle's observations to the own grid, growing `bounds` by the changed cells
  /// (the voxel layer overrides it). Called with mutex_ held.
  virtual void applyToGrid(const std::vector<const Observation*>& observations, Bounds& bounds);
  /// Set the own cells of the footprint at the robot pose free (mutex_ held); nothing when a
  /// corner is off the grid, as costmap_2d.
  virtual void clearFootprint(double robot_x, double robot_y, double robot_yaw, Bounds& bounds);

  mutable std::mutex mutex_;  ///< guards the observations and the own grid

private:
  /// One kept observation of a source and the time it was taken.
  struct Kept
  {
    ros::Time stamp;
    Observation observation;
  };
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
    double observation_persistence = 0.0;  // s; 0: the newest observation only
    std::deque<Kept> kept;                 // newest last
    ros::Time last_update;
    ros::Subscriber sub;
  };

  void scanCallback(const sensor_msgs::LaserScan::ConstPtr& msg, std::size_t source);
  void cloudCallback(const sensor_msgs::PointCloud2::ConstPtr& msg, std::size_t source);
  void reconfigure(e2map_core_ros::ObstacleLayerConfig& config, uint32_t level);
  // append to pending_ (mutex_ held); drops data while disabled and keeps the newest kMaxPending
  void queue(Observation observation);
  // keep a sensor observation in its source's buffer (mutex_ held)
  void keep(std::size_t source, const ros::Time& stamp, Observation observation);
  // drop the observations older than the persistence of their source (mutex_ held)
  void purgeStale();
  void readSources(ros::NodeHandle& nh);

  static constexpr std::size_t kMaxPending = 100;

  std::vector<std::unique_ptr<Source>> sources_;
  std::deque<Observation> pending_;
  std::vector<Observation> static_observations_;
  bool redraw_ = false;
  CombinationMethod combination_method_ = CombinationMethod::kMaximum;
  bool track_unknown_space_ = false;
  bool footprint_clearing_enabled_ = true;
  double transform_tolerance_ = 0.3;
  std::string global_frame_;
  std::unique_ptr<dynamic_reconfigure::Server<e2map_core_ros::ObstacleLayerConfig>> dsrv_;
};

}  // namespace costmap
}  // namespace e2map
