#include <e2map_core/mapping/map_builder_config.hpp>

#include <cmath>
#include <string>

namespace e2map
{
namespace mapping
{
namespace
{

Status bad(const std::string& what)
{
  return Status::failure(ErrorCode::kInvalidInput, what);
}

bool positive(double v)
{
  return std::isfinite(v) && v > 0.0;
}

}  // namespace

const char* toString(InsertionMode mode)
{
  switch (mode)
  {
    case InsertionMode::kScanKeys:
      return "scan_keys";
    case InsertionMode::kOctomapDiscrete:
      return "octomap_discrete";
    case InsertionMode::kOctomapRays:
      return "octomap_rays";
  }
  return "unknown";
}

Status CameraIntrinsics::validate() const
{
  if (width <= 0 || height <= 0)
    return bad("camera intrinsics: width and height must be > 0 (got " + std::to_string(width) + " x " +
               std::to_string(height) + ")");
  if (!positive(fx))
    return bad("camera intrinsics: fx must be finite and > 0");
  if (!positive(fy))
    return bad("camera intrinsics: fy must be finite and > 0");
  if (!std::isfinite(cx) || cx < 0.0 || cx > width)
    return bad("camera intrinsics: cx must be finite and inside the image [0, width]");
  if (!std::isfinite(cy) || cy < 0.0 || cy > height)
    return bad("camera intrinsics: cy must be finite and inside the image [0, height]");
  return Status::success();
}

namespace
{

Status validateGeometry(const MapBuilderConfig& c)
{
  const std::string grid = c.geometry().validate();
  if (!grid.empty())
    return bad("map builder config: resolution/origin_x/origin_y/width/height: " + grid);
  if (!positive(c.min_depth))
    return bad("map builder config: min_depth must be finite and > 0");
  if (!positive(c.max_depth) || c.max_depth <= c.min_depth)
    return bad("map builder config: max_depth must be finite and > min_depth");
  if (c.pixel_stride < 1)
    return bad("map builder config: pixel_stride must be >= 1");
  if (!std::isfinite(c.filter_min_z) || !std::isfinite(c.filter_max_z) || c.filter_max_z <= c.filter_min_z)
    return bad("map builder config: filter_min_z < filter_max_z (finite) required");
  if (!std::isfinite(c.voxel_size))
    return bad("map builder config: voxel_size must be finite");
  if (!std::isfinite(c.band_min_z) || !std::isfinite(c.band_max_z) || c.band_max_z <= c.band_min_z)
    return bad("map builder config: band_min_z < band_max_z (finite) required");
  if (!std::isfinite(c.free_max_z) || c.free_max_z <= c.band_min_z)
    return bad("map builder config: free_max_z > band_min_z (finite) required");
  return Status::success();
}

Status validateOctomap(const MapBuilderConfig& c)
{
  if (!positive(c.octomap_resolution))
    return bad("map builder config: octomap_resolution must be finite and > 0");
  if (!std::isfinite(c.occupied_threshold) || c.occupied_threshold <= 0.0 || c.occupied_threshold >= 1.0)
    return bad("map builder config: occupied_threshold must be in (0, 1)");
  if (!std::isfinite(c.prob_hit) || c.prob_hit <= 0.5 || c.prob_hit >= 1.0)
    return bad("map builder config: prob_hit must be in (0.5, 1)");
  if (!std::isfinite(c.prob_miss) || c.prob_miss <= 0.0 || c.prob_miss >= 0.5)
    return bad("map builder config: prob_miss must be in (0, 0.5)");
  if (!std::isfinite(c.clamping_min) || c.clamping_min <= 0.0 || c.clamping_min >= c.occupied_threshold)
    return bad("map builder config: clamping_min must be in (0, occupied_threshold)");
  if (!std::isfinite(c.clamping_max) || c.clamping_max <= c.occupied_threshold || c.clamping_max >= 1.0)
    return bad("map builder config: clamping_max must be in (occupied_threshold, 1)");
  if (std::string(toString(c.insertion)) == "unknown")
    return bad("map builder config: insertion is not an InsertionMode");
  if (!std::isfinite(c.carve_voxel_size))
    return bad("map builder config: carve_voxel_size must be finite");
  if (!std::isfinite(c.max_ray_length))
    return bad("map builder config: max_ray_length must be finite (<= 0 for unlimited)");
  return Status::success();
}

}  // namespace

Status MapBuilderConfig::validate() const
{
  Status s = validateGeometry(*this);
  if (!s.ok())
    return s;
  s = validateOctomap(*this);
  if (!s.ok())
    return s;
  if (!std::isfinite(surface_offset) || surface_offset < 0.0 || surface_offset > 0.5 * octomap_resolution)
    return bad("map builder config: surface_offset must be in [0, octomap_resolution / 2]");
  if (close_cells > 99 || open_cells > 99)
    return bad("map builder config: close_cells and open_cells must be <= 99");
  if (!std::isfinite(feature_depth_power) || feature_depth_power < 0.0 || feature_depth_power > 4.0)
    return bad("map builder config: feature_depth_power must be in [0, 4]");
  return Status::success();
}

}  // namespace mapping
}  // namespace e2map
