#pragma once
// Ray-cast depth and id images of a floor plane and axis-aligned boxes, for the map builder's
// gtests and benchmark (header-only, no dependencies beyond Eigen and the builder's types).

#include <e2map_core/mapping/map_builder.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace e2map
{
namespace mapping
{
namespace synthetic
{

/// An axis-aligned box [lo, hi] in the map frame with the id its pixels get.
struct Box
{
  Eigen::Vector3d lo;
  Eigen::Vector3d hi;
  uint16_t id = 0;
};

/// A floor at z = 0 (optional) and boxes.
struct Scene
{
  bool floor = true;
  uint16_t floor_id = 0;
  std::vector<Box> boxes;
};

/// A rendered frame (owns its images).
struct Image
{
  std::vector<float> depth;
  std::vector<uint16_t> ids;
};

/// T_map_optical of a camera at (x, y, z) heading `yaw` and pitched down by `pitch` [rad].
inline Eigen::Matrix4d cameraPose(double x, double y, double z, double yaw, double pitch)
{
  const Eigen::Vector3d f(std::cos(yaw) * std::cos(pitch), std::sin(yaw) * std::cos(pitch), -std::sin(pitch));
  const Eigen::Vector3d r(std::sin(yaw), -std::cos(yaw), 0.0);
  const Eigen::Vector3d d = f.cross(r);
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t.block<3, 1>(0, 0) = r;
  t.block<3, 1>(0, 1) = d;
  t.block<3, 1>(0, 2) = f;
  t.block<3, 1>(0, 3) = Eigen::Vector3d(x, y, z);
  return t;
}

/// Intrinsics of a w x h camera with horizontal field of view `hfov` [rad].
inline CameraIntrinsics intrinsics(int w, int h, double hfov)
{
  const double f = 0.5 * w / std::tan(0.5 * hfov);
  return CameraIntrinsics{w, h, f, f, 0.5 * w, 0.5 * h};
}

/// Ray parameter of the first hit of o + t d with box b (t > 0), or +inf.
inline double hitBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Box& b)
{
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k)
  {
    if (std::abs(d[k]) < 1e-12)
    {
      if (o[k] < b.lo[k] || o[k] > b.hi[k])
        return std::numeric_limits<double>::infinity();
      continue;
    }
    double a = (b.lo[k] - o[k]) / d[k], c = (b.hi[k] - o[k]) / d[k];
    if (a > c)
      std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
  }
  return t0 <= t1 && t0 > 1e-9 ? t0 : std::numeric_limits<double>::infinity();
}

/// Depth (metres along optical z; NaN where nothing is hit) and ids of `scene`.
inline Image render(const Scene& scene, const CameraIntrinsics& k, const Eigen::Matrix4d& pose)
{
  Image img;
  img.depth.assign(static_cast<std::size_t>(k.width) * k.height, std::numeric_limits<float>::quiet_NaN());
  img.ids.assign(img.depth.size(), 0);
  const Eigen::Matrix3d r = pose.topLeftCorner<3, 3>();
  const Eigen::Vector3d o = pose.topRightCorner<3, 1>();
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u)
    {
      // ray with optical z = 1, so the ray parameter is the depth
      const Eigen::Vector3d d = r * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      double best = std::numeric_limits<double>::infinity();
      uint16_t id = 0;
      if (scene.floor && d.z() < -1e-12 && o.z() > 0.0)
      {
        best = -o.z() / d.z();
        id = scene.floor_id;
      }
      for (const Box& b : scene.boxes)
      {
        const double t = hitBox(o, d, b);
        if (t < best)
        {
          best = t;
          id = b.id;
        }
      }
      if (std::isfinite(best))
      {
        img.depth[static_cast<std::size_t>(v) * k.width + u] = static_cast<float>(best);
        img.ids[static_cast<std::size_t>(v) * k.width + u] = id;
      }
    }
  return img;
}

/// A Frame viewing `img` (no features).
inline Frame frameOf(const Image& img, const CameraIntrinsics& k, const Eigen::Matrix4d& pose)
{
  Frame f;
  f.depth = ImageView<float>{img.depth.data(), k.width, k.height, 1};
  f.intrinsics = k;
  f.T_map_optical = pose;
  return f;
}

}  // namespace synthetic
}  // namespace mapping
}  // namespace e2map
