#pragma once
// The costmap as the navigation plugins see it (the role of costmap_2d's Costmap2DROS):
// it owns the layered costmap (e2map_core, costmap layers after Lu et al. 2014) loaded
// from a private namespace, updates it around the robot, and hands out immutable snapshots
// of the master grid, so that the planner thread and the control thread never wait for
// each other or for a costmap update.

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>

#include "e2map_core_ros/costmap/layered_costmap_ros.hpp"
#include "e2map_planner_ros/costmap_view.hpp"

namespace e2map
{

/// Owns the layered costmap and publishes immutable snapshots of its master grid; the
/// CostmapView the plugins get. Thread-safe: update() from one thread, the rest from any.
class NavigationCostmap : public CostmapView
{
public:
  /// Loads the layered costmap (e2map_core's LayeredCostmapROS) from the parameters under
  /// `nh` (e.g. "~costmap", config/costmap.yaml: frames, footprint, `plugins` list of
  /// {name, type}). Throws std::runtime_error with a message when a layer cannot be loaded.
  NavigationCostmap(const ros::NodeHandle& nh, tf2_ros::Buffer& tf);
  ~NavigationCostmap() override;
  NavigationCostmap(const NavigationCostmap&) = delete;
  NavigationCostmap& operator=(const NavigationCostmap&) = delete;

  /// Lets every layer update the master grid around the robot, then publishes a new snapshot
  /// if any cell changed. Appends the linear indices of the changed cells to `changed`
  /// (all cells when the geometry changed). Returns false with `error` when no robot pose
  /// or no map is available yet (the previous snapshot stays).
  bool update(std::vector<int>* changed, std::string* error);
  /// Same, at a given robot pose (global frame) instead of the one from tf (plan_node
  /// uses it when no robot is running).
  bool updateAt(double robot_x, double robot_y, double robot_yaw, std::vector<int>* changed, std::string* error);
  /// True when every enabled layer has its data (e.g. the static map and the emotion cost arrived).
  bool isCurrent() const;
  /// The underlying layered costmap (for tests and adapters).
  costmap::LayeredCostmapROS& layered() { return *layered_; }

  /// The newest master grid (nullptr before the first successful update()).
  std::shared_ptr<const costmap::Costmap2D> snapshot() const override;

  /// Robot pose in the global frame from tf (latest transform). False with `error` when the
  /// transform is missing or older than transform_tolerance.
  bool getRobotPose(geometry_msgs::PoseStamped& pose, std::string* error) const override;
  /// Footprint of the layered costmap (robot frame, m).
  std::vector<costmap::FootprintPoint> footprint() const override;
  /// Inscribed radius of the footprint (m).
  double inscribedRadius() const override;

  /// Transforms a pose into the global frame; false with `error` on a tf failure.
  bool toGlobalFrame(const geometry_msgs::PoseStamped& in, geometry_msgs::PoseStamped& out, std::string* error) const;

  /// Frame of the grid and of plans.
  const std::string& globalFrame() const override { return global_frame_; }
  /// Frame of the robot.
  const std::string& robotBaseFrame() const { return robot_base_frame_; }
  /// The tf buffer used for lookups.
  tf2_ros::Buffer& tf() const { return tf_; }
  /// Number of snapshots published so far (changes whenever the grid changed).
  std::uint64_t version() const override;

private:
  /// Robot pose x, y [m], yaw [rad] in the global frame, as the layered costmap reads it from
  /// tf. False with `error` (when not null) set to its message when there is none.
  bool robotPose2D(double& x, double& y, double& yaw, std::string* error) const;

  tf2_ros::Buffer& tf_;
  double transform_tolerance_{0.3};
  std::unique_ptr<costmap::LayeredCostmapROS> layered_;
  std::string global_frame_;
  std::string robot_base_frame_;
  mutable std::mutex mutex_;
  std::shared_ptr<const costmap::Costmap2D> snapshot_;
  std::uint64_t version_{0};
};

}  // namespace e2map
