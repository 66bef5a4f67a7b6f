#pragma once
// Voxel layer (plugin "e2map_core/VoxelLayer"): the obstacle layer with a column voxel grid
// (e2map_core/costmap/voxel_grid.hpp) instead of a flat grid, as costmap_2d's voxel layer: rays
// clear the voxels they pass in 3-D, points mark their voxel, and each column becomes one cost
// by mark_threshold / unknown_threshold. Same sources and parameters as the obstacle layer plus
// origin_z, z_resolution, z_voxels, unknown_threshold, mark_threshold (costmap_2d's names and
// defaults). Parameters: e2map_core_ros/README.md.

#include "e2map_core/costmap/voxel_grid.hpp"
#include "e2map_core_ros/costmap/obstacle_layer.hpp"

namespace e2map
{
namespace costmap
{
class VoxelLayer : public ObstacleLayer
{
public:
  VoxelLayer() = default;

  /// Re-size the voxel columns with the own grid (every voxel unknown).
  void matchSize() override;
  /// Shift the voxel columns with the master (rolling window).
  void onOriginChanged() override;
  /// Every voxel unknown again (and the obstacle layer's reset).
  void reset() override;
  /// The voxel columns (for tests and tools).
  const VoxelGrid& voxels() const { return voxels_; }

protected:
  void onInitialize() override;
  /// Clear and mark voxels, then project the changed columns into the own grid.
  void applyToGrid(const std::vector<const Observation*>& observations, Bounds& bounds) override;

private:
  VoxelGrid voxels_;
};

}  // namespace costmap
}  // namespace e2map
