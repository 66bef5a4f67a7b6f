#include "octomap_insertion.hpp"

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <vector>

namespace e2map
{
namespace mapping
{
namespace
{

constexpr uint8_t kFreeMark = 1;
constexpr uint8_t kOccupiedMark = 2;
constexpr std::size_t kMaxDenseCells = std::size_t(1) << 26;  // 64 MiB of marks at most

/// One byte per voxel of the scan's key bounding box: each voxel is collected once per scan
/// without sorting or hashing the ~10^5-10^6 ray keys.
class KeyMarks
{
public:
  KeyMarks(const octomap::OcTreeKey& lo, const octomap::OcTreeKey& hi) : lo_(lo)
  {
    for (int i = 0; i < 3; ++i)
      size_[i] = static_cast<std::size_t>(hi[i] - lo[i]) + 1;
    if (size_[0] * size_[1] * size_[2] <= kMaxDenseCells)
      marks_.assign(size_[0] * size_[1] * size_[2], 0);
  }

  bool dense() const { return !marks_.empty(); }

  /// Sets `mark` on `k`; true if `k` had no mark before.
  bool mark(const octomap::OcTreeKey& k, uint8_t mark)
  {
    uint8_t& m = marks_[index(k)];
    const bool first = m == 0;
    m |= mark;
    return first;
  }

  uint8_t get(const octomap::OcTreeKey& k) const { return marks_[index(k)]; }

private:
  std::size_t index(const octomap::OcTreeKey& k) const
  {
    return (static_cast<std::size_t>(k[2] - lo_[2]) * size_[1] + (k[1] - lo_[1])) * size_[0] + (k[0] - lo_[0]);
  }

  octomap::OcTreeKey lo_;
  std::size_t size_[3] = {0, 0, 0};
  std::vector<uint8_t> marks_;
};

/// Endpoint keys (within max_range) and the ray ends (cut at max_range) of the scan.
void scanKeys(const octomap::OcTree& tree, const pcl::PointCloud<pcl::PointXYZ>& endpoints,
              const pcl::PointCloud<pcl::PointXYZ>& ray_targets, const octomap::point3d& origin, double max_range,
              std::vector<octomap::OcTreeKey>& hits, std::vector<octomap::point3d>& ends)
{
  octomap::OcTreeKey key;
  for (const pcl::PointXYZ& p : endpoints)
  {
    const octomap::point3d end(p.x, p.y, p.z);
    if ((max_range <= 0.0 || (end - origin).norm() <= max_range) && tree.coordToKeyChecked(end, key))
      hits.push_back(key);
  }
  for (const pcl::PointXYZ& p : ray_targets)
  {
    octomap::point3d end(p.x, p.y, p.z);
    const double range = (end - origin).norm();
    if (max_range > 0.0 && range > max_range)
      end = origin + (end - origin) * static_cast<float>(max_range / range);
    if (tree.coordToKeyChecked(end, key))
      ends.push_back(end);
  }
}

}  // namespace

SaturationMirror::SaturationMirror(const octomap::OcTree& tree, double x0, double y0, double z0, double x1, double y1,
                                   double z1)
{
  octomap::OcTreeKey hi;
  if (!tree.coordToKeyChecked(x0, y0, z0, lo_) || !tree.coordToKeyChecked(x1, y1, z1, hi))
    return;
  for (int i = 0; i < 3; ++i)
    size_[i] = static_cast<std::size_t>(hi[i] - lo_[i]) + 1;
  if (size_[0] * size_[1] * size_[2] <= (std::size_t(1) << 28))
    state_.assign(size_[0] * size_[1] * size_[2], 0);
}

uint8_t* SaturationMirror::find(const octomap::OcTreeKey& k)
{
  if (state_.empty())
    return nullptr;
  std::size_t idx = 0;
  for (int i = 2; i >= 0; --i)
  {
    if (k[i] < lo_[i] || static_cast<std::size_t>(k[i] - lo_[i]) >= size_[i])
      return nullptr;
    idx = idx * size_[i] + (k[i] - lo_[i]);
  }
  return &state_[idx];
}

void SaturationMirror::update(octomap::OcTree& tree, const octomap::OcTreeKey& key, bool occupied)
{
  uint8_t* state = find(key);
  const uint8_t clamped = occupied ? 2 : 1;
  if (state && *state == clamped)
    return;
  const octomap::OcTreeNode* node = tree.updateNode(key, occupied, true);
  if (!state || !node)
    return;
  const float l = node->getLogOdds();
  *state = l >= tree.getClampingThresMaxLog() ? 2 : (l <= tree.getClampingThresMinLog() ? 1 : 0);
}

void insertScanOctomap(octomap::OcTree& tree, const pcl::PointCloud<pcl::PointXYZ>& endpoints,
                       const octomap::point3d& origin, double max_range, bool discretize, SaturationMirror& mirror)
{
  octomap::Pointcloud cloud;
  cloud.reserve(endpoints.size());
  for (const pcl::PointXYZ& p : endpoints)
    cloud.push_back(p.x, p.y, p.z);
  octomap::KeySet free_cells, occupied_cells;
  if (discretize)
    tree.computeDiscreteUpdate(cloud, origin, free_cells, occupied_cells, max_range);
  else
    tree.computeUpdate(cloud, origin, free_cells, occupied_cells, max_range);
  for (const octomap::OcTreeKey& k : free_cells)
    if (occupied_cells.find(k) == occupied_cells.end())
      mirror.update(tree, k, false);
  for (const octomap::OcTreeKey& k : occupied_cells)
    mirror.update(tree, k, true);
}

void insertScan(octomap::OcTree& tree, const pcl::PointCloud<pcl::PointXYZ>& endpoints,
                const pcl::PointCloud<pcl::PointXYZ>& ray_targets, const octomap::point3d& origin, double max_range,
                bool carve, SaturationMirror& mirror)
{
  octomap::OcTreeKey origin_key;
  if (!tree.coordToKeyChecked(origin, origin_key))
    return;
  std::vector<octomap::OcTreeKey> hits;
  std::vector<octomap::point3d> ends;
  scanKeys(tree, endpoints, ray_targets, origin, max_range, hits, ends);
  octomap::OcTreeKey lo = origin_key, hi = origin_key;
  auto grow = [&](const octomap::OcTreeKey& k) {
    for (int i = 0; i < 3; ++i)
    {
      lo[i] = std::min(lo[i], k[i]);
      hi[i] = std::max(hi[i], k[i]);
    }
  };
  for (const octomap::OcTreeKey& k : hits)
    grow(k);
  for (const octomap::point3d& e : ends)
    grow(tree.coordToKey(e));
  KeyMarks marks(lo, hi);
  if (!marks.dense())  // a huge scan: OctoMap's own discretised key collection
  {
    insertScanOctomap(tree, endpoints, origin, max_range, true, mirror);
    return;
  }
  std::vector<octomap::OcTreeKey> occupied, free_keys;
  for (const octomap::OcTreeKey& k : hits)
    if (marks.mark(k, kOccupiedMark))
      occupied.push_back(k);
  if (carve)
  {
    octomap::KeyRay ray;
    for (const octomap::point3d& e : ends)
      if (tree.computeRayKeys(origin, e, ray))
        for (const octomap::OcTreeKey& k : ray)
          if (marks.mark(k, kFreeMark))
            free_keys.push_back(k);
  }
  for (const octomap::OcTreeKey& k : free_keys)
    mirror.update(tree, k, false);
  for (const octomap::OcTreeKey& k : occupied)
    mirror.update(tree, k, true);
}

}  // namespace mapping
}  // namespace e2map
