// Map I/O: map_server YAML + image maps (PGM, PNG) as starting maps and as map_server's values.
#include <gtest/gtest.h>

#include <e2map_core/map_io.hpp>

#include "map_io_test_helpers.hpp"

using namespace e2map;
using namespace e2map::test;

namespace
{
/// A temporary folder per test.
class MapServerYaml : public TempDirTest
{
};
}  // namespace

TEST_F(MapServerYaml, MapServerImport)
{
  // 4 x 3 image, first row = top of the map (iy = 2).
  MapImage img;
  img.width = 4;
  img.height = 3;
  img.pixels = {0,   254, 205, 100,  // top row: occupied, free, unknown, p = 0.608 -> unknown
                50,  254, 254, 254,  // p = 0.804 -> occupied
                254, 254, 254, 0};
  ASSERT_TRUE(writeMapImage(dir_ + "/plain.pgm", img).ok());
  writeText(dir_ + "/plain.yaml",
            "image: plain.pgm\nresolution: 0.1\norigin: [1.0, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
            "free_thresh: 0.196\n");
  OccupancyMap occ;
  Status r = loadMapServerYaml(dir_ + "/plain.yaml", occ);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(occ.geometry.width(), 4);
  EXPECT_EQ(occ.geometry.height(), 3);
  EXPECT_DOUBLE_EQ(occ.geometry.originX(), 1.0);
  EXPECT_DOUBLE_EQ(occ.geometry.originY(), -2.0);
  const std::vector<int8_t> expected = {kFreeCell,     kFreeCell, kFreeCell,    kOccupiedCell,  // iy = 0
                                        kOccupiedCell, kFreeCell, kFreeCell,    kFreeCell,      // iy = 1
                                        kOccupiedCell, kFreeCell, kUnknownCell, kUnknownCell};  // iy = 2
  EXPECT_EQ(occ.occupancy, expected);

  // negate: p = v / 255.
  writeText(dir_ + "/neg.yaml", "image: plain.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 1\n");
  ASSERT_TRUE(loadMapServerYaml(dir_ + "/neg.yaml", occ).ok());
  EXPECT_EQ(occ.occupancy[0], kOccupiedCell);   // 254 -> p = 0.996
  EXPECT_EQ(occ.occupancy[3], kFreeCell);       // 0 -> p = 0
  EXPECT_EQ(occ.occupancy[8], kFreeCell);       // 0
  EXPECT_EQ(occ.occupancy[10], kOccupiedCell);  // 205 -> p = 0.804

  // As a starting E2Map: no features, emotion from the occupied cells.
  E2Map map;
  r = loadMap(dir_ + "/plain.yaml", EmotionConfig(), map);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(map.occupiedCount(), 3u);
  EXPECT_EQ(map.features().dim(), 0);
  EXPECT_FLOAT_EQ(map.emotion().gaussian(0).sigma_x, static_cast<float>(kDefaultSigma0));

  // Bad map_server YAMLs.
  OccupancyMap untouched = occ;
  writeText(dir_ + "/bad1.yaml", "image: plain.pgm\nresolution: -0.1\norigin: [0, 0, 0]\n");
  r = loadMapServerYaml(dir_ + "/bad1.yaml", occ);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.message.find("resolution"), std::string::npos);
  writeText(dir_ + "/bad2.yaml", "image: nothere.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  r = loadMapServerYaml(dir_ + "/bad2.yaml", occ);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.message.find("nothere.pgm: missing file"), std::string::npos) << r.message;
  writeText(dir_ + "/bad3.yaml", "image: plain.pgm\nresolution: 0.1\norigin: [0, 0, 0.5]\n");
  EXPECT_FALSE(loadMapServerYaml(dir_ + "/bad3.yaml", occ).ok());
  writeText(dir_ + "/bad4.yaml", "image: plain.pgm\nresolution: 0.1\n");
  r = loadMapServerYaml(dir_ + "/bad4.yaml", occ);
  EXPECT_NE(r.message.find("missing key 'origin'"), std::string::npos) << r.message;
  writeText(dir_ + "/bad5.yaml", "image: plain.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nfree_thresh: 0.9\n");
  EXPECT_FALSE(loadMapServerYaml(dir_ + "/bad5.yaml", occ).ok());
  EXPECT_EQ(occ.occupancy, untouched.occupancy);
  r = loadMap(dir_ + "/nothing.yaml", EmotionConfig(), map);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(map.occupiedCount(), 3u);
}

TEST_F(MapServerYaml, MapServerOwnValues)
{
  // map_server's own OccupancyGrid values (what the costmap's static layer reads) per mode.
  // 4 x 2 image; first row = top of the map (iy = 1).
  MapImage img;
  img.width = 4;
  img.height = 2;
  img.pixels = {0,  128, 205, 254,  // p = 1.0, 0.498, 0.196078 (> free_thresh 0.196), 0.004
                77, 100, 101, 49};  // p = 0.698, 0.608, 0.604, 0.808
  ASSERT_TRUE(writeMapImage(dir_ + "/v.pgm", img).ok());
  const std::string keys = "image: v.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n";
  writeText(dir_ + "/trinary.yaml", keys);
  writeText(dir_ + "/scale.yaml", keys + "mode: scale\n");
  writeText(dir_ + "/raw.yaml", keys + "mode: raw\n");
  const std::vector<int8_t> trinary = {100, -1, -1, 100, 100, -1, -1, 0};
  OccupancyMap occ;
  ASSERT_TRUE(loadMapServerYaml(dir_ + "/trinary.yaml", occ, MapServerValues::kOccupancyGrid).ok());
  EXPECT_EQ(occ.occupancy, trinary);
  // scale: round(99 * (p - 0.196) / (0.65 - 0.196)) between the thresholds
  ASSERT_TRUE(loadMapServerYaml(dir_ + "/scale.yaml", occ, MapServerValues::kOccupancyGrid).ok());
  EXPECT_EQ(occ.occupancy, (std::vector<int8_t>{100, 90, 89, 100, 100, 66, 0, 0}));
  ASSERT_TRUE(loadMapServerYaml(dir_ + "/scale.yaml", occ).ok());  // E2Map occupancy: trinary
  EXPECT_EQ(occ.occupancy, trinary);
  // raw: the pixel value, > 100 unknown; as E2Map occupancy >= 50 occupied
  ASSERT_TRUE(loadMapServerYaml(dir_ + "/raw.yaml", occ, MapServerValues::kOccupancyGrid).ok());
  EXPECT_EQ(occ.occupancy, (std::vector<int8_t>{77, 100, -1, 49, 0, -1, -1, -1}));
  ASSERT_TRUE(loadMapServerYaml(dir_ + "/raw.yaml", occ).ok());
  EXPECT_EQ(occ.occupancy, (std::vector<int8_t>{100, 100, -1, 0, 0, -1, -1, -1}));

  // negate flips black and white: p = v / 255
  writeText(dir_ + "/neg.yaml", keys + "negate: 1\n");
  ASSERT_TRUE(loadMapServerYaml(dir_ + "/neg.yaml", occ, MapServerValues::kOccupancyGrid).ok());
  EXPECT_EQ(occ.occupancy, (std::vector<int8_t>{-1, -1, -1, 0, 0, -1, 100, 100}));

  // Another image decoder (the static layer's OpenCV one) takes the resolved image path.
  std::string asked;
  const MapImageReader fixed = [&asked, &img](const std::string& path, MapImage& out) {
    asked = path;
    out = img;
    return Status::success();
  };
  writeText(dir_ + "/png.yaml", "image: v.png\nresolution: 0.1\norigin: [0, 0, 0]\n");
  ASSERT_TRUE(loadMapServerYaml(dir_ + "/png.yaml", occ, MapServerValues::kOccupancyGrid, fixed).ok());
  EXPECT_EQ(asked, dir_ + "/v.png");
  EXPECT_EQ(occ.occupancy, trinary);

  // Failures leave the map untouched: a decoder's error, a decoder's inconsistent image,
  // malformed YAML, a missing YAML.
  const MapImageReader failing = [](const std::string& path, MapImage&) {
    return Status::failure(ErrorCode::kInvalidInput, "cannot read map image '" + path + "'");
  };
  Status r = loadMapServerYaml(dir_ + "/png.yaml", occ, MapServerValues::kOccupancyGrid, failing);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.message.find("cannot read map image '" + dir_ + "/v.png'"), std::string::npos) << r.message;
  const MapImageReader inconsistent = [](const std::string&, MapImage& out) {
    out.width = 3;
    out.height = 3;
    out.pixels.assign(8, 0);
    return Status::success();
  };
  r = loadMapServerYaml(dir_ + "/png.yaml", occ, MapServerValues::kOccupancyGrid, inconsistent);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.message.find("image size does not match its pixels"), std::string::npos) << r.message;
  writeText(dir_ + "/broken.yaml", "resolution: [\n");
  EXPECT_FALSE(loadMapServerYaml(dir_ + "/broken.yaml", occ, MapServerValues::kOccupancyGrid).ok());
  r = loadMapServerYaml(dir_ + "/missing.yaml", occ, MapServerValues::kOccupancyGrid);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.message.find("missing.yaml"), std::string::npos) << r.message;
  EXPECT_EQ(occ.occupancy, trinary);
  EXPECT_EQ(occ.info.image_path, dir_ + "/v.png");
}

TEST_F(MapServerYaml, PngMap)
{
  // The same 4 x 2 map as a PNG: identical cells to the PGM.
  MapImage img;
  img.width = 4;
  img.height = 2;
  img.pixels = {0, 128, 205, 254, 77, 100, 101, 49};
  ASSERT_TRUE(writeMapImage(dir_ + "/m.png", img).ok());
  ASSERT_TRUE(writeMapImage(dir_ + "/m.pgm", img).ok());
  EXPECT_EQ(readText(dir_ + "/m.png").substr(1, 3), "PNG");
  writeText(dir_ + "/png.yaml", "image: m.png\nresolution: 0.1\norigin: [0, 0, 0]\nmode: scale\n");
  writeText(dir_ + "/pgm.yaml", "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nmode: scale\n");
  OccupancyMap from_png, from_pgm;
  Status r = loadMapServerYaml(dir_ + "/png.yaml", from_png, MapServerValues::kOccupancyGrid);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_TRUE(loadMapServerYaml(dir_ + "/pgm.yaml", from_pgm, MapServerValues::kOccupancyGrid).ok());
  EXPECT_EQ(from_png.occupancy, (std::vector<int8_t>{100, 90, 89, 100, 100, 66, 0, 0}));
  EXPECT_EQ(from_png.occupancy, from_pgm.occupancy);
  // ... and as a starting E2Map.
  E2Map map;
  r = loadMap(dir_ + "/png.yaml", EmotionConfig(), map);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(map.occupiedCount(), 3u);
  // A damaged PNG fails naming the file.
  writeText(dir_ + "/m.png", readText(dir_ + "/m.png").substr(0, 20));
  r = loadMapServerYaml(dir_ + "/png.yaml", from_png, MapServerValues::kOccupancyGrid);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.code, ErrorCode::kInvalidInput);
  EXPECT_NE(r.message.find(dir_ + "/m.png: cannot decode the image: damaged or truncated PNG"), std::string::npos)
      << r.message;
  EXPECT_EQ(from_png.occupancy, from_pgm.occupancy);
}

TEST_F(MapServerYaml, SaveWritesATrinaryPgmMap)
{
  const GridGeometry g(0.1, 0.5, -1.0, 3, 2);
  const std::vector<int8_t> occ = {kOccupiedCell, kFreeCell, kUnknownCell, kFreeCell, kFreeCell, kOccupiedCell};
  ASSERT_TRUE(saveMapServerYaml(dir_ + "/out", "m", g, occ).ok());
  EXPECT_EQ(readText(dir_ + "/out/m.pgm"), std::string("P5\n3 2\n255\n") + std::string("\xfe\xfe\x00\x00\xfe\xcd", 6));
  EXPECT_FALSE(hasTemporaryFiles(dir_ + "/out"));
  OccupancyMap back;
  ASSERT_TRUE(loadMapServerYaml(dir_ + "/out/m.yaml", back).ok());
  EXPECT_EQ(back.occupancy, occ);
  EXPECT_TRUE(back.geometry == g);
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
