// Map builder: per-cell features, a running view-weighted mean of pixel features, in ids mode
// (ids image + table, with the argmax label per cell) and in dense mode (feature image).
#include "synthetic_scene.hpp"

#include <e2map_core/mapping/map_builder.hpp>

#include <gtest/gtest.h>

#include <cmath>

using namespace e2map;
using namespace e2map::mapping;
namespace syn = e2map::mapping::synthetic;

namespace
{

constexpr double kPi = 3.14159265358979323846;
constexpr int kDim = 4;

const CameraIntrinsics& camera()
{
  static const CameraIntrinsics k = syn::intrinsics(80, 60, 80.0 * kPi / 180.0);
  return k;
}

/// Integrates the floor (id 1) seen from `pose` with the one-row-per-id `table`.
void seeIds(MapBuilder& b, const Eigen::Matrix4d& pose, const std::vector<float>& table, uint16_t floor_id = 1)
{
  syn::Scene scene;
  scene.floor_id = floor_id;
  const syn::Image img = syn::render(scene, camera(), pose);
  Frame f = syn::frameOf(img, camera(), pose);
  f.ids = ImageView<uint16_t>{img.ids.data(), camera().width, camera().height, 1};
  f.table = ImageView<float>{table.data(), kDim, static_cast<int>(table.size() / kDim), 1};
  const IntegrateResult r = b.integrate(f);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.stats.feature_points > 0, floor_id != 0);
}

Eigen::Matrix4d lowView()
{
  return syn::cameraPose(1.0, 2.0, 1.0, 0.0, 0.5);
}

}  // namespace

TEST(MapBuilderFeatures, SamePoseTwiceGivesTheEqualMean)
{
  MapBuilder b(MapBuilderConfig{}, kDim);
  seeIds(b, lowView(), {0, 0, 0, 0, 1, 0, 0, 0});
  seeIds(b, lowView(), {0, 0, 0, 0, 0, 1, 0, 0});
  seeIds(b, lowView(), {0, 0, 0, 0, 0, 1, 0, 0});
  const auto [cells, feats] = b.features();
  ASSERT_GT(cells.size(), 100u);
  ASSERT_EQ(feats.size(), cells.size() * kDim);
  for (std::size_t i = 1; i < cells.size(); ++i)
    ASSERT_LT(cells[i - 1], cells[i]);
  for (std::size_t i = 0; i < cells.size(); ++i)
  {
    EXPECT_NEAR(feats[i * kDim], 1.0 / 3.0, 1e-5);
    EXPECT_NEAR(feats[i * kDim + 1], 2.0 / 3.0, 1e-5);
    EXPECT_EQ(feats[i * kDim + 2], 0.0f);
  }
}

TEST(MapBuilderFeatures, NearViewsWeighMoreWithInverseSquareDepth)
{
  // the same floor seen from 1 m (feature e0) and from 2.5 m (feature e1) height
  auto meanE0 = [](double power) {
    MapBuilderConfig c;
    c.feature_depth_power = power;
    MapBuilder b(c, kDim);
    seeIds(b, syn::cameraPose(1.0, 2.0, 1.0, 0.0, 0.8), {0, 0, 0, 0, 1, 0, 0, 0});
    seeIds(b, syn::cameraPose(1.0, 2.0, 2.5, 0.0, 0.8), {0, 0, 0, 0, 0, 1, 0, 0});
    const auto [cells, feats] = b.features();
    double sum = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (feats[i * kDim] > 0.0f && feats[i * kDim + 1] > 0.0f)  // seen by both
      {
        EXPECT_NEAR(feats[i * kDim] + feats[i * kDim + 1], 1.0, 1e-5);
        sum += feats[i * kDim];
        ++n;
      }
    EXPECT_GT(n, 20);
    return sum / n;
  };
  const double uniform = meanE0(0.0), inverse_square = meanE0(2.0);
  EXPECT_GT(inverse_square, uniform + 0.05);
}

TEST(MapBuilderFeatures, LabelIdsAreTheArgmaxOfTheAccumulatedWeight)
{
  MapBuilder b(MapBuilderConfig{}, kDim);
  const std::vector<float> table = {0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0};
  seeIds(b, lowView(), table, 1);
  seeIds(b, lowView(), table, 2);
  seeIds(b, lowView(), table, 2);
  const std::vector<uint16_t> labels = b.labelIds();
  const auto [cells, feats] = b.features();
  ASSERT_FALSE(cells.empty());
  for (int32_t cell : cells)
    EXPECT_EQ(labels[static_cast<std::size_t>(cell)], 2);
  std::size_t labelled = 0;
  for (uint16_t l : labels)
    labelled += l != 0;
  EXPECT_EQ(labelled, cells.size());
}

TEST(MapBuilderFeatures, IdZeroIsNotAveraged)
{
  MapBuilder b(MapBuilderConfig{}, kDim);
  seeIds(b, lowView(), {5, 5, 5, 5}, 0);  // every pixel has id 0
  EXPECT_TRUE(b.features().first.empty());
  EXPECT_EQ(b.frames(), 1);
}

TEST(MapBuilderFeatures, DenseFeaturesAreSampledNearestAtAnyResolution)
{
  // camera straight down: image columns u < cx see y > 2, the others y < 2
  MapBuilder b(MapBuilderConfig{}, 2);
  const Eigen::Matrix4d pose = syn::cameraPose(2.0, 2.0, 1.5, 0.0, 0.5 * kPi);
  const syn::Image img = syn::render(syn::Scene{}, camera(), pose);
  // 3 x 2 feature image: left column (1, 0), right column (0, 1), bottom right row NaN
  const float nan = std::nanf("");
  const std::vector<float> dense = {1, 0, 0, 1, 1, 0, 0, 1, 1, 0, nan, nan};
  Frame f = syn::frameOf(img, camera(), pose);
  f.features = ImageView<float>{dense.data(), 2, 3, 2};
  const IntegrateResult r = b.integrate(f);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(r.stats.feature_points, r.stats.points);  // the NaN third is skipped
  const auto [cells, feats] = b.features();
  ASSERT_FALSE(cells.empty());
  for (std::size_t i = 0; i < cells.size(); ++i)
  {
    int ix = 0, iy = 0;
    b.geometry().cellOf(static_cast<std::size_t>(cells[i]), ix, iy);
    double x = 0.0, y = 0.0;
    b.geometry().cellToWorld(ix, iy, x, y);
    if (y > 2.1)
    {
      EXPECT_EQ(feats[2 * i], 1.0f) << x << ", " << y;
    }
    else if (y < 1.9)
    {
      EXPECT_EQ(feats[2 * i + 1], 1.0f) << x << ", " << y;
    }
  }
}
