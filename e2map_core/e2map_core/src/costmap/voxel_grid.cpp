#include "e2map_core/costmap/voxel_grid.hpp"

#include <algorithm>
#include <bitset>
#include <cmath>
#include <string>

namespace e2map
{
namespace costmap
{
namespace
{
int bits(std::uint16_t v)
{
  return static_cast<int>(std::bitset<16>(v).count());
}
}  // namespace

bool VoxelGrid::configure(const VoxelConfig& config, std::string& error)
{
  if (config.z_voxels < 1 || config.z_voxels > 16)
  {
    error = "z_voxels must be in 1..16, got " + std::to_string(config.z_voxels);
    return false;
  }
  if (!std::isfinite(config.z_resolution) || config.z_resolution <= 0.0 || !std::isfinite(config.origin_z))
  {
    error = "z_resolution must be > 0 and origin_z finite";
    return false;
  }
  if (config.unknown_threshold < 0 || config.mark_threshold < 0)
  {
    error = "unknown_threshold and mark_threshold must be >= 0";
    return false;
  }
  config_ = config;
  reset();
  return true;
}

void VoxelGrid::resize(int size_x, int size_y)
{
  size_x_ = std::max(size_x, 0);
  size_y_ = std::max(size_y, 0);
  reset();
}

void VoxelGrid::reset()
{
  const std::size_t n = static_cast<std::size_t>(size_x_) * static_cast<std::size_t>(size_y_);
  marked_.assign(n, 0);
  known_.assign(n, 0);
}

void VoxelGrid::shift(int dx, int dy)
{
  std::vector<std::uint16_t> marked(marked_.size(), 0);
  std::vector<std::uint16_t> known(known_.size(), 0);
  for (int iy = std::max(0, -dy); iy < std::min(size_y_, size_y_ - dy); ++iy)
  {
    for (int ix = std::max(0, -dx); ix < std::min(size_x_, size_x_ - dx); ++ix)
    {
      marked[index(ix, iy)] = marked_[index(ix + dx, iy + dy)];
      known[index(ix, iy)] = known_[index(ix + dx, iy + dy)];
    }
  }
  marked_.swap(marked);
  known_.swap(known);
}

int VoxelGrid::voxelOf(double z) const
{
  const double v = std::floor((z - config_.origin_z) / config_.z_resolution);
  return v < 0.0 || v >= config_.z_voxels ? -1 : static_cast<int>(v);
}

void VoxelGrid::clearRay3D(const Costmap2D& grid, const Observation& o, const Point3& end,
                           std::vector<std::uint8_t>& touched)
{
  const double dx = end.x - o.origin.x;
  const double dy = end.y - o.origin.y;
  const double dz = end.z - o.origin.z;
  const double length = std::sqrt(dx * dx + dy * dy + dz * dz);
  if (!(length > 0.0))
  {
    return;
  }
  // samples every half of the smallest voxel edge, stopping before the end voxel
  const double reach = std::min(length, o.raytrace_range);
  const double step = 0.5 * std::min(grid.resolution(), config_.z_resolution);
  const double end_margin = reach < length ? 0.0 : step;
  for (double t = 0.0; t < reach - end_margin; t += step)
  {
    const double s = t / length;
    int ix = 0;
    int iy = 0;
    const int k = voxelOf(o.origin.z + s * dz);
    if (k < 0 || !grid.worldToMap(o.origin.x + s * dx, o.origin.y + s * dy, ix, iy))
    {
      continue;
    }
    int ex = 0;
    int ey = 0;
    if (grid.worldToMap(end.x, end.y, ex, ey) && ex == ix && ey == iy && voxelOf(end.z) == k)
    {
      break;  // the end voxel itself is not cleared
    }
    const std::size_t i = index(ix, iy);
    const auto bit = static_cast<std::uint16_t>(1u << k);
    if ((marked_[i] & bit) != 0 || (known_[i] & bit) == 0)
    {
      marked_[i] = static_cast<std::uint16_t>(marked_[i] & ~bit);
      known_[i] = static_cast<std::uint16_t>(known_[i] | bit);
      touched[i] = 1;
    }
  }
}

void VoxelGrid::markPoint(const Costmap2D& grid, const Observation& o, const Point3& p,
                          std::vector<std::uint8_t>& touched)
{
  if (p.z < o.min_obstacle_height || p.z > o.max_obstacle_height)
  {
    return;
  }
  if (std::hypot(p.x - o.origin.x, p.y - o.origin.y) > o.obstacle_range)
  {
    return;
  }
  int ix = 0;
  int iy = 0;
  const int k = voxelOf(p.z);
  if (k < 0 || !grid.worldToMap(p.x, p.y, ix, iy))
  {
    return;
  }
  const std::size_t i = index(ix, iy);
  const auto bit = static_cast<std::uint16_t>(1u << k);
  if ((marked_[i] & bit) == 0)
  {
    marked_[i] = static_cast<std::uint16_t>(marked_[i] | bit);
    known_[i] = static_cast<std::uint16_t>(known_[i] | bit);
    touched[i] = 1;
  }
}

void VoxelGrid::apply(const Costmap2D& grid, const std::vector<const Observation*>& observations,
                      std::vector<std::pair<int, int>>& changed)
{
  if (grid.sizeX() != size_x_ || grid.sizeY() != size_y_)
  {
    resize(grid.sizeX(), grid.sizeY());
  }
  std::vector<std::uint8_t> touched(marked_.size(), 0);
  auto finite = [](const Point3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); };
  for (const Observation* op : observations)
  {
    const Observation& o = *op;
    if (!o.clearing || !finite(o.origin))
    {
      continue;
    }
    for (const Point3& p : o.points)
    {
      if (finite(p))
      {
        clearRay3D(grid, o, p, touched);
      }
    }
  }
  for (const Observation* op : observations)
  {
    const Observation& o = *op;
    if (!o.marking || !finite(o.origin))
    {
      continue;
    }
    for (const Point3& p : o.points)
    {
      if (finite(p))
      {
        markPoint(grid, o, p, touched);
      }
    }
  }
  for (std::size_t i = 0; i < touched.size(); ++i)
  {
    if (touched[i] != 0)
    {
      changed.emplace_back(static_cast<int>(i % static_cast<std::size_t>(size_x_)),
                           static_cast<int>(i / static_cast<std::size_t>(size_x_)));
    }
  }
}

std::uint8_t VoxelGrid::columnCost(int ix, int iy) const
{
  const std::size_t i = index(ix, iy);
  if (bits(marked_[i]) > config_.mark_threshold)
  {
    return kLethalObstacle;
  }
  const int unknown = config_.z_voxels - bits(known_[i]);
  return unknown <= config_.unknown_threshold ? kFreeSpace : kNoInformation;
}

}  // namespace costmap
}  // namespace e2map
