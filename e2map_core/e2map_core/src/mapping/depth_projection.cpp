#include <e2map_core/mapping/depth_projection.hpp>

#include <Eigen/Dense>

#include <cmath>

namespace e2map
{
namespace mapping
{

DepthPoints backProject(const ImageView<float>& depth, const CameraIntrinsics& intrinsics, int stride, double min_depth,
                        double max_depth, double surface_offset)
{
  DepthPoints out;
  stride = stride < 1 ? 1 : stride;
  const int cols = (depth.width + stride - 1) / stride;
  const int rows = (depth.height + stride - 1) / stride;
  out.cloud.reserve(static_cast<std::size_t>(cols) * rows);
  out.pixel.reserve(static_cast<std::size_t>(cols) * rows);
  out.depth.reserve(static_cast<std::size_t>(cols) * rows);
  const float inv_fx = static_cast<float>(1.0 / intrinsics.fx);
  const float inv_fy = static_cast<float>(1.0 / intrinsics.fy);
  const float cx = static_cast<float>(intrinsics.cx);
  const float cy = static_cast<float>(intrinsics.cy);
  const float offset = static_cast<float>(surface_offset);
  for (int v = 0; v < depth.height; v += stride)
  {
    const float* row = depth.data + static_cast<std::size_t>(v) * depth.width;
    const float ry = (static_cast<float>(v) - cy) * inv_fy;
    for (int u = 0; u < depth.width; u += stride)
    {
      ++out.pixels;
      const float z = row[u];
      if (!std::isfinite(z) || z <= 0.0f)
      {
        ++out.skipped_invalid;
        continue;
      }
      if (z < min_depth || z > max_depth)
      {
        ++out.skipped_range;
        continue;
      }
      const float rx = (static_cast<float>(u) - cx) * inv_fx;
      // the ray through the pixel is (rx, ry, 1) z; moving the point by `offset` along it scales it
      const float s = offset > 0.0f ? 1.0f + offset / (z * std::sqrt(rx * rx + ry * ry + 1.0f)) : 1.0f;
      out.cloud.push_back(pcl::PointXYZ(rx * z * s, ry * z * s, z * s));
      out.pixel.push_back(v * depth.width + u);
      out.depth.push_back(z);
    }
  }
  return out;
}

Status validatePose(const Eigen::Matrix4d& pose)
{
  if (!pose.allFinite())
    return Status::failure(ErrorCode::kInvalidInput, "camera pose T_map_optical is not finite");
  if (pose(3, 0) != 0.0 || pose(3, 1) != 0.0 || pose(3, 2) != 0.0 || pose(3, 3) != 1.0)
    return Status::failure(ErrorCode::kInvalidInput, "camera pose T_map_optical: last row must be (0 0 0 1)");
  const Eigen::Matrix3d r = pose.topLeftCorner<3, 3>();
  const double err = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (err > 1e-3 || std::abs(r.determinant() - 1.0) > 1e-3)
    return Status::failure(ErrorCode::kInvalidInput,
                           "camera pose T_map_optical: rotation is not rigid (orthonormal, det +1)");
  return Status::success();
}

}  // namespace mapping
}  // namespace e2map
