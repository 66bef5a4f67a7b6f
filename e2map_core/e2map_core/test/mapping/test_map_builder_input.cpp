// Map builder: bad frames and bad configurations are refused with a message naming the
// problem, and a refused frame changes nothing; invalid depths are skipped and counted.
#include "synthetic_scene.hpp"

#include <e2map_core/mapping/depth_projection.hpp>
#include <e2map_core/mapping/map_builder.hpp>

#include <octomap/OcTree.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

using namespace e2map;
using namespace e2map::mapping;
namespace syn = e2map::mapping::synthetic;

namespace
{

constexpr double kPi = 3.14159265358979323846;
constexpr int kDim = 3;

struct Snapshot
{
  std::vector<int8_t> occupancy;
  std::pair<std::vector<int32_t>, std::vector<float>> features;
  std::vector<uint16_t> labels;
  int frames;
  std::size_t nodes;
};

Snapshot snapshot(MapBuilder& b)
{
  return Snapshot{b.occupancy(), b.features(), b.labelIds(), b.frames(), b.octree().size()};
}

void expectSame(const Snapshot& a, const Snapshot& b)
{
  EXPECT_EQ(a.occupancy, b.occupancy);
  EXPECT_EQ(a.features, b.features);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_EQ(a.nodes, b.nodes);
}

/// A valid ids-mode frame of a box on the floor, with its own storage.
struct GoodFrame
{
  CameraIntrinsics k = syn::intrinsics(80, 60, 80.0 * kPi / 180.0);
  Eigen::Matrix4d pose = syn::cameraPose(1.5, 2.0, 1.2, 0.3, 0.5);
  syn::Image img;
  std::vector<float> table = std::vector<float>(3 * kDim, 0.5f);
  std::vector<float> dense = std::vector<float>(4 * 4 * kDim, 0.25f);
  Frame frame;

  GoodFrame()
  {
    syn::Scene scene;
    scene.floor_id = 1;
    scene.boxes.push_back(syn::Box{Eigen::Vector3d(3.0, 2.0, 0.0), Eigen::Vector3d(3.4, 2.6, 0.5), 2});
    img = syn::render(scene, k, pose);
    frame = syn::frameOf(img, k, pose);
    frame.ids = ImageView<uint16_t>{img.ids.data(), k.width, k.height, 1};
    frame.table = ImageView<float>{table.data(), kDim, 3, 1};
  }
};

}  // namespace

TEST(MapBuilderInput, EachBadFrameIsRefusedAndChangesNothing)
{
  MapBuilder b(MapBuilderConfig{}, kDim);
  GoodFrame good;
  ASSERT_TRUE(b.integrate(good.frame).ok());
  const Snapshot before = snapshot(b);
  const std::vector<float> short_depth(79 * 60, 1.0f);
  const std::vector<uint16_t> big_ids(80 * 60, 7);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<std::pair<std::string, std::function<void(Frame&)>>> cases = {
      {"intrinsics",
       [&](Frame& f) {
         f.depth = ImageView<float>{short_depth.data(), 79, 60, 1};
       }},
      {"ids image", [](Frame& f) { f.ids.height = 59; }},
      {"table", [](Frame& f) { f.table.width = kDim - 1; }},
      {"table has only", [&](Frame& f) { f.ids.data = big_ids.data(); }},
      {"not finite", [=](Frame& f) { f.T_map_optical(1, 3) = nan; }},
      {"not rigid", [](Frame& f) { f.T_map_optical.topLeftCorner<3, 3>() *= 1.1; }},
      {"last row", [](Frame& f) { f.T_map_optical(3, 0) = 0.2; }},
      {"fx", [=](Frame& f) { f.intrinsics.fx = nan; }},
      {"cy", [](Frame& f) { f.intrinsics.cy = 200.0; }},
      {"without a table", [](Frame& f) { f.table = ImageView<float>{}; }},
      {"not both",
       [&](Frame& f) {
         f.features = ImageView<float>{good.dense.data(), 4, 4, kDim};
       }},
      {"channels",
       [&](Frame& f) {
         f.ids = ImageView<uint16_t>{};
         f.table = ImageView<float>{};
         f.features = ImageView<float>{good.dense.data(), 4, 4, kDim + 1};
       }},
      {"depth image is empty", [](Frame& f) { f.depth = ImageView<float>{}; }},
  };
  for (const auto& [needle, mutate] : cases)
  {
    Frame f = good.frame;
    mutate(f);
    const IntegrateResult r = b.integrate(f);
    EXPECT_FALSE(r.ok()) << needle;
    EXPECT_EQ(r.code, ErrorCode::kInvalidInput) << needle;
    EXPECT_NE(r.message.find(needle), std::string::npos) << "'" << r.message << "' should name " << needle;
    expectSame(before, snapshot(b));
  }
  MapBuilder geometry_only(MapBuilderConfig{}, 0);
  const IntegrateResult r = geometry_only.integrate(good.frame);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.message.find("feature_dim 0"), std::string::npos) << r.message;
  EXPECT_EQ(geometry_only.frames(), 0);
}

TEST(MapBuilderInput, InvalidDepthsAreSkippedAndCounted)
{
  MapBuilderConfig c;
  c.min_depth = 0.5;
  c.max_depth = 4.0;
  MapBuilder b(c, 0);
  const CameraIntrinsics k = syn::intrinsics(10, 10, 1.0);
  std::vector<float> depth(100, 2.0f);
  depth[0] = std::numeric_limits<float>::quiet_NaN();
  depth[1] = 0.0f;
  depth[2] = std::numeric_limits<float>::infinity();
  depth[3] = -1.0f;
  depth[4] = 0.3f;  // nearer than min_depth
  depth[5] = 4.5f;  // farther than max_depth
  Frame f;
  f.depth = ImageView<float>{depth.data(), 10, 10, 1};
  f.intrinsics = k;
  f.T_map_optical = syn::cameraPose(2.0, 2.0, 1.0, 0.0, 0.3);
  const IntegrateResult r = b.integrate(f);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.stats.pixels, 100);
  EXPECT_EQ(r.stats.skipped_nan, 4);
  EXPECT_EQ(r.stats.skipped_range, 2);
  EXPECT_EQ(r.stats.points, 94);
  MapBuilderConfig strided = c;
  strided.pixel_stride = 2;
  MapBuilder b2(strided, 0);
  EXPECT_EQ(b2.integrate(f).stats.pixels, 25);
}

TEST(MapBuilderInput, BackProjectionFollowsThePinholeModel)
{
  const CameraIntrinsics k{4, 2, 2.0, 4.0, 1.0, 1.0};
  const std::vector<float> depth = {1, 2, 3, 4, 1, 1, 1, 1};
  const DepthPoints p = backProject(ImageView<float>{depth.data(), 4, 2, 1}, k, 1, 0.1, 10.0);
  ASSERT_EQ(p.cloud.size(), 8u);
  EXPECT_FLOAT_EQ(p.cloud[3].x, (3 - 1.0f) / 2.0f * 4.0f);  // u = 3, v = 0, z = 4
  EXPECT_FLOAT_EQ(p.cloud[3].y, (0 - 1.0f) / 4.0f * 4.0f);
  EXPECT_FLOAT_EQ(p.cloud[3].z, 4.0f);
  EXPECT_EQ(p.pixel[5], 5);
}

TEST(MapBuilderInput, ConfigValidationNamesTheField)
{
  const std::vector<std::pair<std::string, std::function<void(MapBuilderConfig&)>>> cases = {
      {"resolution", [](MapBuilderConfig& c) { c.resolution = 0.0; }},
      {"width", [](MapBuilderConfig& c) { c.width = 0; }},
      {"max_depth", [](MapBuilderConfig& c) { c.max_depth = 0.05; }},
      {"pixel_stride", [](MapBuilderConfig& c) { c.pixel_stride = 0; }},
      {"band_min_z", [](MapBuilderConfig& c) { c.band_max_z = c.band_min_z; }},
      {"free_max_z", [](MapBuilderConfig& c) { c.free_max_z = c.band_min_z; }},
      {"prob_hit", [](MapBuilderConfig& c) { c.prob_hit = 0.4; }},
      {"prob_miss", [](MapBuilderConfig& c) { c.prob_miss = 0.6; }},
      {"clamping_max", [](MapBuilderConfig& c) { c.clamping_max = 0.3; }},
      {"octomap_resolution", [](MapBuilderConfig& c) { c.octomap_resolution = std::nan(""); }},
      {"feature_depth_power", [](MapBuilderConfig& c) { c.feature_depth_power = -1.0; }},
      {"surface_offset", [](MapBuilderConfig& c) { c.surface_offset = 0.03; }},
  };
  EXPECT_TRUE(MapBuilderConfig{}.validate().ok());
  for (const auto& [field, mutate] : cases)
  {
    MapBuilderConfig c;
    mutate(c);
    const Status s = c.validate();
    EXPECT_FALSE(s.ok()) << field;
    EXPECT_NE(s.message.find(field), std::string::npos) << "'" << s.message << "' should name " << field;
    EXPECT_THROW(MapBuilder(c, 0), std::invalid_argument) << field;
  }
}
