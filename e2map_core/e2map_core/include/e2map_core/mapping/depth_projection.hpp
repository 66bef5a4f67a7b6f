#pragma once
// Back-projection of a depth image into 3-D points (pinhole model) and the pose checks the map
// builder applies before using a camera pose.

#include <e2map_core/mapping/image_view.hpp>
#include <e2map_core/mapping/map_builder_config.hpp>

#include <Eigen/Core>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <vector>

namespace e2map
{
namespace mapping
{

/// Points of one depth image in the camera optical frame (z forward, x right, y down).
struct DepthPoints
{
  pcl::PointCloud<pcl::PointXYZ> cloud;  ///< one point per valid strided pixel
  std::vector<int32_t> pixel;            ///< row-major pixel index (v * width + u) of each point
  std::vector<float> depth;              ///< depth of each point [m]
  int pixels = 0;                        ///< strided pixels looked at
  int skipped_invalid = 0;               ///< NaN, inf or 0: no return
  int skipped_range = 0;                 ///< finite but outside [min_depth, max_depth]
};

/// Back-projects every `stride`-th pixel of `depth` (float32 metres along the optical z axis)
/// with `intrinsics` (whose size must match; not checked here). Depths that are not finite,
/// are <= 0, or lie outside [min_depth, max_depth] give no point and are counted. Each point is
/// moved `surface_offset` metres farther along its viewing ray (behind the surface it lies on),
/// so that a surface on a voxel boundary marks the voxel behind it, not the free one in front;
/// `depth` keeps the measured depth.
DepthPoints backProject(const ImageView<float>& depth, const CameraIntrinsics& intrinsics, int stride, double min_depth,
                        double max_depth, double surface_offset = 0.0);

/// Ok if `pose` is finite, its last row is (0 0 0 1) and its rotation is orthonormal with
/// determinant +1 (tolerance 1e-3); else kInvalidInput saying what is wrong.
Status validatePose(const Eigen::Matrix4d& pose);

}  // namespace mapping
}  // namespace e2map
