#include "e2map_core_ros/costmap/voxel_layer.hpp"

#include <cmath>
#include <stdexcept>

#include <pluginlib/class_list_macros.hpp>

PLUGINLIB_EXPORT_CLASS(e2map::costmap::VoxelLayer, e2map::costmap::Layer)

namespace e2map
{
namespace costmap
{
void VoxelLayer::onInitialize()
{
  ros::NodeHandle nh(ns());
  VoxelConfig config;
  nh.param("origin_z", config.origin_z, config.origin_z);
  nh.param("z_resolution", config.z_resolution, config.z_resolution);
  nh.param("z_voxels", config.z_voxels, config.z_voxels);
  nh.param("unknown_threshold", config.unknown_threshold, config.unknown_threshold);
  nh.param("mark_threshold", config.mark_threshold, config.mark_threshold);
  std::string error;
  if (!voxels_.configure(config, error))
  {
    throw std::invalid_argument("voxel layer " + name() + ": " + error);
  }
  ObstacleLayer::onInitialize();
}

void VoxelLayer::applyToGrid(const std::vector<const Observation*>& observations, Bounds& bounds)
{
  std::vector<std::pair<int, int>> changed;
  voxels_.apply(grid_, observations, changed);
  for (const auto& c : changed)
  {
    const std::uint8_t cost = voxels_.columnCost(c.first, c.second);
    if (grid_.cost(c.first, c.second) != cost)
    {
      grid_.setCost(c.first, c.second, cost);
      touchCell(c.first, c.second, bounds);
    }
  }
}

void VoxelLayer::matchSize()
{
  ObstacleLayer::matchSize();
  std::lock_guard<std::mutex> lock(mutex_);
  voxels_.resize(grid_.sizeX(), grid_.sizeY());
}

void VoxelLayer::onOriginChanged()
{
  std::lock_guard<std::mutex> lock(mutex_);
  const double old_x = grid_.originX();
  const double old_y = grid_.originY();
  GridLayer::onOriginChanged();
  const int dx = static_cast<int>(std::lround((grid_.originX() - old_x) / grid_.resolution()));
  const int dy = static_cast<int>(std::lround((grid_.originY() - old_y) / grid_.resolution()));
  voxels_.shift(dx, dy);
}

void VoxelLayer::reset()
{
  ObstacleLayer::reset();
  std::lock_guard<std::mutex> lock(mutex_);
  voxels_.reset();
}

}  // namespace costmap
}  // namespace e2map
