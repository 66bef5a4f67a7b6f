#pragma once
// Insertion of one filtered scan into an OctoMap tree (private to the map builder).

#include <octomap/OcTree.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <vector>

namespace e2map
{
namespace mapping
{

/// Which voxels of a fixed box of the tree are clamped (saturated) free or occupied, so the
/// scan insertion skips their updates without searching the tree (the updates would not
/// change them: OctoMap's own early abort, answered from one byte per voxel).
class SaturationMirror
{
public:
  /// Mirrors the voxels of `tree` in [x0, x1] x [y0, y1] x [z0, z1] (nothing if that box holds
  /// more than 2^28 voxels); all unsaturated.
  SaturationMirror(const octomap::OcTree& tree, double x0, double y0, double z0, double x1, double y1, double z1);

  /// Updates the voxel `key` of `tree` as a hit or a miss, unless it is clamped that way already.
  void update(octomap::OcTree& tree, const octomap::OcTreeKey& key, bool occupied);

private:
  uint8_t* find(const octomap::OcTreeKey& k);

  octomap::OcTreeKey lo_;
  std::size_t size_[3] = {0, 0, 0};
  std::vector<uint8_t> state_;  ///< 0 not clamped, 1 clamped free, 2 clamped occupied
};

/// Marks the voxel of each of `endpoints` occupied once and, if `carve`, every voxel on the rays
/// from `origin` to `ray_targets` (but not an endpoint voxel) free once. Rays longer than
/// `max_range` (> 0) are cut there and their endpoint is not marked. Keys are collected in
/// sorted vectors (one update per voxel per scan); inner nodes are left to be updated lazily.
void insertScan(octomap::OcTree& tree, const pcl::PointCloud<pcl::PointXYZ>& endpoints,
                const pcl::PointCloud<pcl::PointXYZ>& ray_targets, const octomap::point3d& origin, double max_range,
                bool carve, SaturationMirror& mirror);

/// The same with OctoMap's own key collection (computeUpdate, one ray per endpoint, or
/// computeDiscreteUpdate, one ray per endpoint voxel) and every endpoint as a ray target.
void insertScanOctomap(octomap::OcTree& tree, const pcl::PointCloud<pcl::PointXYZ>& endpoints,
                       const octomap::point3d& origin, double max_range, bool discretize, SaturationMirror& mirror);

}  // namespace mapping
}  // namespace e2map
