#pragma once
// What the navigation plugins (global planners, local controllers) may see of the costmap:
// an abstract, read-only view, so that the plugin interfaces depend neither on tf nor on the
// concrete layered costmap (NavigationCostmap implements it; tests and adapters to other
// costmaps can implement it too). The role of the part of costmap_2d's Costmap2DROS that
// nav_core plugins use.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <geometry_msgs/PoseStamped.h>

#include "e2map_core/costmap/costmap_2d.hpp"
#include "e2map_core/costmap/footprint.hpp"

namespace e2map
{

/// Read-only costmap as the navigation plugins see it. Thread-safe in every implementation:
/// the planner and the control thread call it concurrently.
class CostmapView
{
public:
  virtual ~CostmapView() = default;

  /// The newest master grid, immutable (costs 0..254 free..lethal, 255 unknown; see
  /// e2map_core/costmap/cost_values.hpp); nullptr before the first costmap update.
  virtual std::shared_ptr<const costmap::Costmap2D> snapshot() const = 0;
  /// Increments whenever snapshot() returns a new grid: incremental planners compare it
  /// (or the snapshot pointer) to know whether to feed changes.
  virtual std::uint64_t version() const = 0;
  /// Frame of the grid, of plans and of the poses the plugins get.
  virtual const std::string& globalFrame() const = 0;
  /// Robot pose in the global frame (newest); false with `error` when unavailable.
  virtual bool getRobotPose(geometry_msgs::PoseStamped& pose, std::string* error) const = 0;
  /// Robot footprint polygon in the robot frame (m).
  virtual std::vector<costmap::FootprintPoint> footprint() const = 0;
  /// Radius of the largest circle inside the footprint (m).
  virtual double inscribedRadius() const = 0;

protected:
  CostmapView() = default;
};

}  // namespace e2map
