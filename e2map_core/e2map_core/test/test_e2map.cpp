// E2Map container: occupancy classes, float16 feature layer, labels.
#include <gtest/gtest.h>

#include <e2map_core/e2map.hpp>

#include <cmath>
#include <cstring>
#include <limits>

using namespace e2map;

TEST(Half, KnownValues)
{
  EXPECT_EQ(floatToHalf(0.0f), 0x0000);
  EXPECT_EQ(floatToHalf(-0.0f), 0x8000);
  EXPECT_EQ(floatToHalf(1.0f), 0x3c00);
  EXPECT_EQ(floatToHalf(-2.0f), 0xc000);
  EXPECT_EQ(floatToHalf(0.5f), 0x3800);
  EXPECT_EQ(floatToHalf(65504.0f), 0x7bff);  // largest half
  EXPECT_EQ(floatToHalf(65520.0f), 0x7c00);  // rounds to inf
  EXPECT_EQ(floatToHalf(1e6f), 0x7c00);
  EXPECT_EQ(floatToHalf(std::numeric_limits<float>::infinity()), 0x7c00);
  EXPECT_EQ(floatToHalf(std::ldexp(1.0f, -14)), 0x0400);  // smallest normal
  EXPECT_EQ(floatToHalf(std::ldexp(1.0f, -24)), 0x0001);  // smallest subnormal
  EXPECT_EQ(floatToHalf(std::ldexp(1.0f, -25)), 0x0000);  // halfway to 0: ties to even
  EXPECT_EQ(floatToHalf(std::ldexp(1.5f, -25)), 0x0001);
  EXPECT_EQ(floatToHalf(0.1f), 0x2e66);                          // numpy: np.float16(0.1).view('u2') = 0x2e66
  EXPECT_EQ(floatToHalf(1.0f + std::ldexp(1.0f, -11)), 0x3c00);  // halfway, ties to even
  EXPECT_EQ(floatToHalf(1.0f + std::ldexp(3.0f, -11)), 0x3c02);  // halfway, ties to even (up)
  uint16_t nan = floatToHalf(std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(nan & 0x7c00, 0x7c00);
  EXPECT_NE(nan & 0x03ff, 0);
  EXPECT_EQ(halfToFloat(0x3555), 0.333251953125f);
  EXPECT_EQ(halfToFloat(0x0001), std::ldexp(1.0f, -24));
  EXPECT_EQ(halfToFloat(0x03ff), std::ldexp(1023.0f, -24));
  EXPECT_TRUE(std::isinf(halfToFloat(0xfc00)));
  EXPECT_TRUE(std::isnan(halfToFloat(0x7e00)));
}

TEST(Half, EveryHalfRoundTrips)
{
  int checked = 0;
  for (uint32_t h = 0; h <= 0xffff; ++h)
  {
    const float f = halfToFloat(static_cast<uint16_t>(h));
    if (std::isnan(f))
      continue;
    ASSERT_EQ(floatToHalf(f), h) << std::hex << h;
    ++checked;
  }
  EXPECT_EQ(checked, 65536 - 2 * 1023);
}

TEST(FeatureLayer, SetFindAndConvert)
{
  FeatureLayer f;
  const std::size_t grid = 100;
  EXPECT_NE(f.setFeature(3, {1.0f, 2.0f}, grid), "");  // dim 0
  ASSERT_EQ(f.setDim(2), "");
  ASSERT_EQ(f.setFeature(50, {1.0f, -0.5f}, grid), "");
  ASSERT_EQ(f.setFeature(7, {0.25f, 3.0f}, grid), "");   // inserted before
  ASSERT_EQ(f.setFeature(50, {2.0f, 4.0f}, grid), "");   // overwritten
  EXPECT_NE(f.setFeature(100, {1.0f, 1.0f}, grid), "");  // outside
  EXPECT_NE(f.setFeature(8, {1.0f}, grid), "");          // wrong size
  EXPECT_EQ(f.cells(), (std::vector<int32_t>{7, 50}));
  EXPECT_EQ(f.find(50), 1);
  EXPECT_EQ(f.find(8), -1);
  EXPECT_EQ(f.feature(0), (std::vector<float>{0.25f, 3.0f}));
  EXPECT_EQ(f.feature(1), (std::vector<float>{2.0f, 4.0f}));
  EXPECT_EQ(f.halfData(), (std::vector<uint16_t>{0x3400, 0x4200, 0x4000, 0x4400}));
  EXPECT_NE(f.setDim(3), "");  // non-empty
  // Bulk set: validation and no change on error.
  EXPECT_NE(f.set(2, {5, 3}, std::vector<uint16_t>(4), grid), "");  // unsorted
  EXPECT_NE(f.set(2, {5}, std::vector<uint16_t>(3), grid), "");     // size
  EXPECT_EQ(f.cells(), (std::vector<int32_t>{7, 50}));
  ASSERT_EQ(f.set(512, {1, 2, 3}, std::vector<uint16_t>(3 * 512, 0x3c00), grid), "");
  EXPECT_EQ(f.dim(), 512);
  EXPECT_EQ(f.count(), 3u);
  EXPECT_EQ(f.bytesAllocated(), 3u * 512u * 2u + 3u * 4u);  // float16 block + cell index, nothing more
}

TEST(E2Map, CreateClassifiesOccupancy)
{
  const GridGeometry g(0.05, 0.0, 0.0, 4, 2);
  E2Map map;
  ASSERT_EQ(map.create(g, {0, 49, 50, 100, -1, -7, 0, 100}, EmotionConfig()), "");
  EXPECT_EQ(map.occupancy(), (std::vector<int8_t>{0, 0, 100, 100, -1, -1, 0, 100}));
  EXPECT_EQ(map.occupiedCount(), 3u);
  EXPECT_EQ(map.emotion().cells(), (std::vector<int32_t>{2, 3, 7}));
  EXPECT_TRUE(map.isOccupied(3, 1));
  EXPECT_FALSE(map.isOccupied(4, 1));
  EXPECT_EQ(map.frameId(), "map");
  // Errors leave the map unchanged.
  EXPECT_NE(map.create(g, {0, 0}, EmotionConfig()), "");
  EXPECT_NE(map.create(GridGeometry(0.0, 0, 0, 4, 2), std::vector<int8_t>(8, 0), EmotionConfig()), "");
  EXPECT_EQ(map.occupiedCount(), 3u);
}

TEST(E2Map, Labels)
{
  const GridGeometry g(0.05, 0.0, 0.0, 3, 2);
  E2Map map;
  ASSERT_EQ(map.create(g, std::vector<int8_t>(6, 100), EmotionConfig()), "");
  EXPECT_NE(map.setLabels({0, 1, 2, 3, 0, 0}, {"wall", "door"}), "");  // id 3 has no name
  EXPECT_NE(map.setLabels({0, 1}, {"wall"}), "");                      // size
  ASSERT_EQ(map.setLabels({0, 1, 2, 2, 0, 0}, {"wall", "door"}), "");
  EXPECT_EQ(map.labelId("door"), 2);
  EXPECT_EQ(map.labelId("sofa"), 0);
  ASSERT_EQ(map.setLabels({}, {}), "");
  EXPECT_TRUE(map.labels().empty());
}

TEST(E2Map, SetEmotionConfigReinitialises)
{
  const GridGeometry g(0.05, 0.0, 0.0, 30, 30);
  std::vector<int8_t> occ(g.size(), 0);
  occ[g.index(15, 15)] = 100;
  E2Map map;
  ASSERT_EQ(map.create(g, occ, EmotionConfig()), "");
  EmotionConfig c;
  c.sigma0 = 0.1;  // 2 cells
  ASSERT_EQ(map.setEmotionConfig(c), "");
  EXPECT_FLOAT_EQ(map.emotion().gaussian(0).sigma_x, 0.1f);
  EXPECT_NEAR(map.emotion().value(15, 15), 1.0 / (2.0 * M_PI * 4.0), 1e-7);
  c.sigma0 = -1.0;
  EXPECT_NE(map.setEmotionConfig(c), "");
  EXPECT_FLOAT_EQ(map.emotion().gaussian(0).sigma_x, 0.1f);
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
