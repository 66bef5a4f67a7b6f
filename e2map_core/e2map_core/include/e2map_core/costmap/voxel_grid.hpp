#pragma once
// A column voxel grid (ROS-free core of the voxel layer, the role of costmap_2d's voxel_grid):
// each cell of a 2-D grid holds a column of up to 16 voxels of z_resolution metres starting at
// origin_z. A voxel is unknown until a ray passes through it (then free) or a point ends in it
// (then marked). A column is projected to one cost with costmap_2d's parameter names:
//   more than mark_threshold marked voxels            -> 254 (lethal)
//   else at most unknown_threshold unknown voxels      -> 0 (free)
//   else                                               -> 255 (unknown)

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "e2map_core/costmap/costmap_2d.hpp"
#include "e2map_core/costmap/raytrace.hpp"

namespace e2map
{
namespace costmap
{
/// The column parameters (costmap_2d's voxel layer names and defaults).
struct VoxelConfig
{
  double origin_z = 0.0;       ///< m, bottom of the lowest voxel
  double z_resolution = 0.2;   ///< m per voxel
  int z_voxels = 10;           ///< voxels per column, 1..16
  int unknown_threshold = 15;  ///< a column with more unknown voxels stays unknown
  int mark_threshold = 0;      ///< a column with more marked voxels is lethal
};

class VoxelGrid
{
public:
  /// Check a configuration; false with the reason (nothing changes then).
  bool configure(const VoxelConfig& config, std::string& error);
  /// The active configuration.
  const VoxelConfig& config() const { return config_; }
  /// Size the columns to a 2-D grid (every voxel unknown).
  void resize(int size_x, int size_y);
  /// Every voxel unknown again.
  void reset();
  /// Shift the columns by whole cells (rolling window: new cell (x, y) is old (x + dx, y + dy)).
  void shift(int dx, int dy);

  /// Apply observations (clear every ray in 3-D, then mark every end point) in the frame of
  /// `grid` (its geometry; the grid is only read) and list the columns whose voxels changed.
  void apply(const Costmap2D& grid, const std::vector<const Observation*>& observations,
             std::vector<std::pair<int, int>>& changed);
  /// The projected cost of column (ix, iy) (rule above).
  std::uint8_t columnCost(int ix, int iy) const;
  /// Marked voxels of column (ix, iy) (bit k = voxel k).
  std::uint16_t marked(int ix, int iy) const { return marked_[index(ix, iy)]; }
  /// Known (marked or free) voxels of column (ix, iy).
  std::uint16_t known(int ix, int iy) const { return known_[index(ix, iy)]; }

private:
  std::size_t index(int ix, int iy) const
  {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(size_x_) + static_cast<std::size_t>(ix);
  }
  int voxelOf(double z) const;
  void clearRay3D(const Costmap2D& grid, const Observation& o, const Point3& end, std::vector<std::uint8_t>& touched);
  void markPoint(const Costmap2D& grid, const Observation& o, const Point3& p, std::vector<std::uint8_t>& touched);

  VoxelConfig config_;
  int size_x_ = 0;
  int size_y_ = 0;
  std::vector<std::uint16_t> marked_;
  std::vector<std::uint16_t> known_;
};

}  // namespace costmap
}  // namespace e2map
