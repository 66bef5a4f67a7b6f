#include <e2map_core/mapping/depth_projection.hpp>
#include <e2map_core/mapping/map_builder.hpp>

#include "octomap_insertion.hpp"

#include <octomap/OcTree.h>
#include <pcl/common/transforms.h>
#include <pcl/filters/passthrough.h>
#include <pcl/filters/voxel_grid.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace e2map
{
namespace mapping
{
namespace
{

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

Status bad(const std::string& what)
{
  return Status::failure(ErrorCode::kInvalidInput, what);
}

std::string sizeText(int w, int h)
{
  return std::to_string(w) + " x " + std::to_string(h);
}

/// The checks of the optional feature inputs (ids + table, or a dense feature image).
Status checkFeatureInputs(const Frame& f, int feature_dim)
{
  const bool has_ids = !f.ids.empty(), has_table = !f.table.empty(), has_dense = !f.features.empty();
  if (!has_ids && !has_table && !has_dense)
    return Status::success();
  if (feature_dim == 0)
    return bad("features given, but the builder was made with feature_dim 0");
  if (has_dense && (has_ids || has_table))
    return bad("give either ids with table or dense features, not both");
  if (has_dense)
  {
    if (f.features.width <= 0 || f.features.height <= 0)
      return bad("features image is empty (" + sizeText(f.features.width, f.features.height) + ")");
    if (f.features.channels != feature_dim)
      return bad("features image has " + std::to_string(f.features.channels) + " channels, feature_dim is " +
                 std::to_string(feature_dim));
    return Status::success();
  }
  if (!has_ids || !has_table)
    return bad(has_ids ? "ids given without a table" : "table given without ids");
  if (f.ids.width != f.depth.width || f.ids.height != f.depth.height || f.ids.channels != 1)
    return bad("ids image is " + sizeText(f.ids.width, f.ids.height) + ", depth image is " +
               sizeText(f.depth.width, f.depth.height));
  if (f.table.height <= 0 || f.table.width != feature_dim || f.table.channels != 1)
    return bad("table must be [n_ids >= 1, feature_dim " + std::to_string(feature_dim) + "], got [" +
               std::to_string(f.table.height) + ", " + std::to_string(f.table.width) + "]");
  const std::size_t n = static_cast<std::size_t>(f.ids.width) * f.ids.height;
  uint16_t max_id = 0;
  for (std::size_t i = 0; i < n; ++i)
    max_id = f.ids.data[i] > max_id ? f.ids.data[i] : max_id;
  if (max_id >= f.table.height)
    return bad("ids image holds id " + std::to_string(max_id) + ", table has only " + std::to_string(f.table.height) +
               " rows");
  return Status::success();
}

/// Pass-through by height (PCL).
Cloud::Ptr passBand(const Cloud::ConstPtr& map_cloud, const MapBuilderConfig& c)
{
  Cloud::Ptr band(new Cloud);
  pcl::PassThrough<pcl::PointXYZ> pass;
  pass.setInputCloud(map_cloud);
  pass.setFilterFieldName("z");
  pass.setFilterLimits(static_cast<float>(c.filter_min_z), static_cast<float>(c.filter_max_z));
  pass.filter(*band);
  return band;
}

/// VoxelGrid (PCL) with cubic leaves of `leaf` metres; <= 0: a copy.
Cloud voxelFilter(const Cloud::ConstPtr& cloud, double leaf)
{
  if (leaf <= 0.0 || cloud->empty())
    return *cloud;
  Cloud out;
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  const float l = static_cast<float>(leaf);
  grid.setInputCloud(cloud);
  grid.setLeafSize(l, l, l);
  grid.filter(out);
  return out;
}

/// Inserts the scan: every VoxelGrid point is an endpoint; keys collected as `insertion` says.
void insertCloud(octomap::OcTree& tree, const Cloud::ConstPtr& band, const Cloud& endpoints,
                 const Eigen::Vector3d& origin, const MapBuilderConfig& c, SaturationMirror& mirror)
{
  const octomap::point3d sensor(static_cast<float>(origin.x()), static_cast<float>(origin.y()),
                                static_cast<float>(origin.z()));
  const double max_range = c.max_ray_length > 0.0 ? c.max_ray_length : -1.0;
  if (c.insertion == InsertionMode::kScanKeys || !c.carve_free_space)
  {
    const Cloud targets = c.carve_voxel_size > c.voxel_size ? voxelFilter(band, c.carve_voxel_size) : endpoints;
    insertScan(tree, endpoints, targets, sensor, max_range, c.carve_free_space, mirror);
    return;
  }
  insertScanOctomap(tree, endpoints, sensor, max_range, c.insertion == InsertionMode::kOctomapDiscrete, mirror);
}

}  // namespace

MapBuilder::MapBuilder(const MapBuilderConfig& config, int feature_dim) : config_(config), feature_dim_(feature_dim)
{
  const Status s = config.validate();
  if (!s.ok())
    throw std::invalid_argument(s.message);
  if (feature_dim < 0 || feature_dim > 65536)
    throw std::invalid_argument("feature_dim must be in [0, 65536]");
  geometry_ = config.geometry();
  reset();
}

MapBuilder::~MapBuilder() = default;
MapBuilder::MapBuilder(MapBuilder&&) noexcept = default;
MapBuilder& MapBuilder::operator=(MapBuilder&&) noexcept = default;

std::unique_ptr<octomap::OcTree> MapBuilder::makeTree() const
{
  auto tree = std::make_unique<octomap::OcTree>(config_.octomap_resolution);
  tree->setProbHit(config_.prob_hit);
  tree->setProbMiss(config_.prob_miss);
  tree->setClampingThresMin(config_.clamping_min);
  tree->setClampingThresMax(config_.clamping_max);
  tree->setOccupancyThres(config_.occupied_threshold);
  return tree;
}

void MapBuilder::reset()
{
  tree_ = makeTree();
  saturated_ = std::make_unique<SaturationMirror>(
      *tree_, geometry_.originX(), geometry_.originY(), config_.filter_min_z,
      geometry_.originX() + geometry_.width() * geometry_.resolution(),
      geometry_.originY() + geometry_.height() * geometry_.resolution(), config_.filter_max_z);
  inner_stale_ = false;
  frames_ = 0;
  cell_row_.assign(geometry_.size(), -1);
  cell_stamp_.assign(geometry_.size(), 0);
  row_cell_.clear();
  feature_sum_.clear();
  row_weight_.clear();
  id_weight_.clear();
}

Status MapBuilder::check(const Frame& f) const
{
  if (f.depth.empty() || f.depth.width <= 0 || f.depth.height <= 0 || f.depth.channels != 1)
    return bad("depth image is empty or not single-channel");
  const Status k = f.intrinsics.validate();
  if (!k.ok())
    return k;
  if (f.intrinsics.width != f.depth.width || f.intrinsics.height != f.depth.height)
    return bad("depth image is " + sizeText(f.depth.width, f.depth.height) + ", camera intrinsics say " +
               sizeText(f.intrinsics.width, f.intrinsics.height));
  const Status p = validatePose(f.T_map_optical);
  if (!p.ok())
    return p;
  return checkFeatureInputs(f, feature_dim_);
}

const octomap::OcTree& MapBuilder::octree()
{
  if (inner_stale_)
    tree_->updateInnerOccupancy();
  inner_stale_ = false;
  return *tree_;
}

IntegrateResult MapBuilder::integrate(const Frame& frame)
{
  IntegrateResult result;
  const Status s = check(frame);
  if (!s.ok())
  {
    result.code = s.code;
    result.message = s.message;
    return result;
  }
  IntegrateStats& st = result.stats;
  DepthPoints pts = backProject(frame.depth, frame.intrinsics, config_.pixel_stride, config_.min_depth,
                                config_.max_depth, config_.surface_offset);
  st.pixels = pts.pixels;
  st.points = static_cast<int>(pts.cloud.size());
  st.skipped_nan = pts.skipped_invalid;
  st.skipped_range = pts.skipped_range;

  Cloud::Ptr map_cloud(new Cloud);
  const Eigen::Affine3f pose(frame.T_map_optical.cast<float>());
  if (!pts.cloud.empty())  // (PCL warns about an empty cloud)
    pcl::transformPointCloud(pts.cloud, *map_cloud, pose);
  const Cloud::Ptr band = passBand(map_cloud, config_);
  const Cloud filtered = voxelFilter(band, config_.voxel_size);
  st.points_filtered = static_cast<int>(filtered.size());
  ++frames_;
  insertCloud(*tree_, band, filtered, frame.T_map_optical.topRightCorner<3, 1>(), config_, *saturated_);
  inner_stale_ = true;

  std::vector<float> xyz(3 * map_cloud->size());
  for (std::size_t i = 0; i < map_cloud->size(); ++i)
  {
    xyz[3 * i] = (*map_cloud)[i].x;
    xyz[3 * i + 1] = (*map_cloud)[i].y;
    xyz[3 * i + 2] = (*map_cloud)[i].z;
  }
  std::vector<FeatureSample> samples;
  collectSamples(frame, xyz, pts.pixel, pts.depth, samples, st);
  accumulate(frame, samples);
  result.message = "integrated " + std::to_string(st.points) + " points";
  return result;
}

}  // namespace mapping
}  // namespace e2map
