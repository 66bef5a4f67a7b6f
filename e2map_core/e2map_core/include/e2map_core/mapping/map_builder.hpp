#pragma once
// The RGB-D map builder (issue 8): depth frames with camera poses -> OctoMap 3-D occupancy with
// free-space carving -> 2-D occupancy grid, plus a running view-weighted mean of per-pixel
// features in every grid cell. ROS-free; PCL, OctoMap and OpenCV stay inside the sources.

#include <e2map_core/grid_geometry.hpp>
#include <e2map_core/mapping/image_view.hpp>
#include <e2map_core/mapping/map_builder_config.hpp>
#include <e2map_core/result.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace octomap
{
class OcTree;
}

namespace e2map
{
namespace mapping
{

class SaturationMirror;

/// One RGB-D frame. Features come either from `ids` + `table` (ids mode) or from a dense
/// `features` image (dense mode), or not at all (geometry only).
struct Frame
{
  ImageView<float> depth;       ///< float32 metres along optical z; NaN/0/inf = no return
  CameraIntrinsics intrinsics;  ///< of the depth image (same width and height)
  Eigen::Matrix4d T_map_optical = Eigen::Matrix4d::Identity();  ///< camera optical frame in map
  ImageView<uint16_t> ids;                                      ///< optional, depth-sized id per pixel (0 = no feature)
  ImageView<float> table;                                       ///< with ids: [n_ids rows, feature_dim columns]
  ImageView<float> features;                                    ///< optional [fh, fw, feature_dim], any resolution
};

/// Figures of one integrated frame.
struct IntegrateStats
{
  int pixels = 0;           ///< strided pixels looked at
  int points = 0;           ///< valid back-projected points
  int points_filtered = 0;  ///< points inserted into OctoMap after pass-through and VoxelGrid
  int skipped_nan = 0;      ///< NaN, inf or 0 depths (no return)
  int skipped_range = 0;    ///< depths outside [min_depth, max_depth]
  int outside_map = 0;      ///< points outside the 2-D map bounds (no feature update)
  int feature_points = 0;   ///< points whose feature entered a cell mean
  int cells_updated = 0;    ///< distinct grid cells that received points
};

/// Result of MapBuilder::integrate(): ok with stats, or kInvalidInput naming the problem.
struct IntegrateResult : Status
{
  IntegrateStats stats;  ///< valid when ok()
};

/// Builds occupancy and per-cell features from depth frames (see README "Map builder").
class MapBuilder
{
public:
  /// A builder with `config` (throws std::invalid_argument with validate()'s message if it is
  /// invalid) and `feature_dim` feature channels (0 = geometry only).
  MapBuilder(const MapBuilderConfig& config, int feature_dim);
  ~MapBuilder();
  MapBuilder(MapBuilder&&) noexcept;
  MapBuilder& operator=(MapBuilder&&) noexcept;

  /// Checks `frame` completely, then integrates it. On error nothing in the builder changes.
  IntegrateResult integrate(const Frame& frame);

  /// Checks `frame` without integrating it (what integrate() checks first).
  Status check(const Frame& frame) const;

  /// 2-D occupancy, row-major [height][width] with row 0 at the origin: kOccupiedCell where
  /// an occupied voxel lies in the height band, kFreeCell where the band holds only free
  /// voxels, kUnknownCell elsewhere; cleaned by the configured morphology.
  std::vector<int8_t> occupancy() const;

  /// Observed cells (ascending linear index) and their mean features, row k for cells[k].
  std::pair<std::vector<int32_t>, std::vector<float>> features() const;

  /// Per cell the id with the largest accumulated weight (ids mode), 0 = none.
  std::vector<uint16_t> labelIds() const;

  /// Forgets every frame (keeps the configuration).
  void reset();

  /// The configuration.
  const MapBuilderConfig& config() const { return config_; }
  /// The 2-D grid.
  const GridGeometry& geometry() const { return geometry_; }
  /// Feature channels (0 = geometry only).
  int featureDim() const { return feature_dim_; }
  /// Frames integrated since construction or reset().
  int frames() const { return frames_; }
  /// The OctoMap tree (read-only; brings its inner nodes up to date first).
  const octomap::OcTree& octree();

private:
  struct FeatureSample
  {
    uint64_t key;  ///< cell << 32 | source (id, or dense feature pixel)
    float weight;
  };

  void collectSamples(const Frame& frame, const std::vector<float>& xyz, const std::vector<int32_t>& pixels,
                      const std::vector<float>& depths, std::vector<FeatureSample>& samples, IntegrateStats& stats);
  void accumulate(const Frame& frame, std::vector<FeatureSample>& samples);
  int32_t rowOf(int32_t cell);
  std::unique_ptr<octomap::OcTree> makeTree() const;

  MapBuilderConfig config_;
  GridGeometry geometry_;
  int feature_dim_ = 0;
  int frames_ = 0;
  std::unique_ptr<octomap::OcTree> tree_;
  std::unique_ptr<SaturationMirror> saturated_;                     ///< which voxels are clamped (skips updates)
  bool inner_stale_ = false;                                        ///< leaves updated lazily, inner nodes not yet
  std::vector<int32_t> cell_row_;                                   ///< grid cell -> feature row, -1 = none
  std::vector<int32_t> row_cell_;                                   ///< feature row -> grid cell
  std::vector<float> feature_sum_;                                  ///< weighted sums, feature_dim per row
  std::vector<double> row_weight_;                                  ///< total weight per row
  std::vector<std::vector<std::pair<uint16_t, float>>> id_weight_;  ///< (id, weight) per row
  std::vector<uint32_t> cell_stamp_;                                ///< frame number that last touched each cell
};

}  // namespace mapping
}  // namespace e2map
