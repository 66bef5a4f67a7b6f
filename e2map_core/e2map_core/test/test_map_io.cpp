// Map I/O: the E2Map directory format (doc/e2map_format.md) and map_server YAML+PGM import.
#include <gtest/gtest.h>

#include <e2map_core/event_update.hpp>
#include <e2map_core/map_io.hpp>
#include <e2map_core/npy.hpp>

#include "e2map_test_helpers.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

using namespace e2map;

namespace
{
std::string makeTempDir()
{
  char tmpl[] = "/tmp/e2map_test_map_io_XXXXXX";
  const char* d = mkdtemp(tmpl);
  return d ? std::string(d) : std::string();
}

void removeTree(const std::string& dir)
{
  if (!dir.empty() && dir.rfind("/tmp/e2map_test_map_io_", 0) == 0)
    std::system(("rm -rf '" + dir + "'").c_str());
}

bool exists(const std::string& p)
{
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}

void writeText(const std::string& path, const std::string& text)
{
  std::ofstream f(path, std::ios::binary);
  f << text;
}

std::string readText(const std::string& path)
{
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// A 40 x 30 map with walls, two labels, features on some cells and one event applied.
E2Map sampleMap()
{
  const GridGeometry g(0.05, -1.25, 0.5, 40, 30);
  std::vector<int8_t> occ(g.size(), kFreeCell);
  for (int x = 0; x < 40; ++x)
    occ[g.index(x, 0)] = kOccupiedCell;
  for (int y = 10; y < 20; ++y)
    occ[g.index(25, y)] = kOccupiedCell;
  for (int x = 0; x < 5; ++x)
    occ[g.index(x, 29)] = kUnknownCell;
  E2Map map;
  EXPECT_EQ(map.create(g, occ, EmotionConfig()), "");
  std::vector<uint16_t> labels(g.size(), 0);
  for (int x = 0; x < 40; ++x)
    labels[g.index(x, 0)] = 1;
  for (int y = 10; y < 20; ++y)
    labels[g.index(25, y)] = 2;
  EXPECT_EQ(map.setLabels(labels, {"wall", "door"}), "");
  EXPECT_EQ(map.features().setDim(8), "");
  for (std::size_t i = 0; i < g.size(); i += 7)
  {
    std::vector<float> f(8);
    for (int c = 0; c < 8; ++c)
      f[c] = 0.001f * static_cast<float>(i) - 0.25f * c;
    EXPECT_EQ(map.features().setFeature(i, f, g.size()), "");
  }
  map.setEncoder("all-MiniLM-L6-v2");
  EventRequest ev;
  ev.robot_x = -1.25 + 22.5 * 0.05;
  ev.robot_y = 0.5 + 15.5 * 0.05;
  ev.score = 5.0;
  ev.object = "door";
  EXPECT_TRUE(applyEvent(map, ev).ok());
  return map;
}

void expectSameMap(const E2Map& a, const E2Map& b)
{
  EXPECT_TRUE(a.geometry() == b.geometry());
  EXPECT_EQ(a.frameId(), b.frameId());
  EXPECT_EQ(a.occupancy(), b.occupancy());
  EXPECT_EQ(a.labels(), b.labels());
  EXPECT_EQ(a.labelNames(), b.labelNames());
  EXPECT_EQ(a.encoder(), b.encoder());
  EXPECT_EQ(a.features().dim(), b.features().dim());
  EXPECT_EQ(a.features().cells(), b.features().cells());
  EXPECT_EQ(a.features().halfData(), b.features().halfData());
  e2map::test::expectSameEmotion(a, b);
  const EmotionConfig& ca = a.emotionConfig();
  const EmotionConfig& cb = b.emotionConfig();
  EXPECT_EQ(ca.sigma0, cb.sigma0);
  EXPECT_EQ(ca.threshold, cb.threshold);
  EXPECT_EQ(ca.temperature, cb.temperature);
  EXPECT_EQ(ca.sigma_max, cb.sigma_max);
  EXPECT_EQ(ca.rule, cb.rule);
  EXPECT_EQ(ca.neighbours, cb.neighbours);
  EXPECT_EQ(ca.score_min, cb.score_min);
  EXPECT_EQ(ca.score_max, cb.score_max);
}

class MapIo : public ::testing::Test
{
protected:
  void SetUp() override
  {
    dir_ = makeTempDir();
    ASSERT_FALSE(dir_.empty());
    map_ = sampleMap();
    const IoResult r = saveMap(map_, dir_ + "/map");
    ASSERT_TRUE(r.ok) << r.message;
  }
  void TearDown() override { removeTree(dir_); }

  /// Loads the damaged map and checks it fails naming `file` and `problem`, leaving `into` unchanged.
  void expectLoadFails(const std::string& file, const std::string& problem)
  {
    E2Map into = sampleMap();
    const std::vector<float> field = into.emotion().field();
    const IoResult r = loadMap(dir_ + "/map", EmotionConfig(), into);
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.message.find(file), std::string::npos) << r.message;
    EXPECT_NE(r.message.find(problem), std::string::npos) << r.message;
    EXPECT_EQ(into.emotion().field(), field);
    EXPECT_EQ(into.features().dim(), 8);
  }

  /// Replaces the first `from` in the saved map's e2map.yaml by `to`.
  void editHeader(const std::string& from, const std::string& to)
  {
    std::string h = readText(dir_ + "/map/e2map.yaml");
    const std::size_t at = h.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    h.replace(at, from.size(), to);
    writeText(dir_ + "/map/e2map.yaml", h);
  }

  /// Cuts the last `bytes` bytes off the saved map's file `name`.
  void truncateFile(const std::string& name, std::size_t bytes)
  {
    const std::string p = dir_ + "/map/" + name;
    std::string data = readText(p);
    ASSERT_GT(data.size(), bytes);
    data.resize(data.size() - bytes);
    writeText(p, data);
  }

  std::string dir_;
  E2Map map_;
};
}  // namespace

TEST_F(MapIo, RoundTripIsBitwise)
{
  const std::string d = dir_ + "/map";
  for (const char* f : {"e2map.yaml", "occupancy.yaml", "occupancy.pgm", "features.npy", "feature_cells.npy",
                        "emotion.npy", "emotion_cells.npy", "labels.npy"})
    EXPECT_TRUE(exists(d + "/" + f)) << f;
  for (const char* f : {"e2map.yaml.tmp", "emotion.npy.tmp", "features.npy.tmp", "occupancy.pgm.tmp"})
    EXPECT_FALSE(exists(d + "/" + f)) << f;
  E2Map loaded;
  const IoResult r = loadMap(d, EmotionConfig(), loaded);
  ASSERT_TRUE(r.ok) << r.message;
  expectSameMap(map_, loaded);
  // Also through the header path, and saving again gives the same bytes.
  E2Map again;
  ASSERT_TRUE(loadMap(d + "/e2map.yaml", EmotionConfig(), again).ok);
  ASSERT_TRUE(saveMap(again, dir_ + "/copy").ok);
  for (const char* f : {"e2map.yaml", "occupancy.pgm", "features.npy", "emotion.npy", "labels.npy"})
    EXPECT_EQ(readText(d + "/" + f), readText(dir_ + "/copy/" + f)) << f;
  // The features file is the plain float16 block: header + M * C * 2 bytes.
  NpyHeader h;
  ASSERT_EQ(readNpyHeader(d + "/features.npy", h), "");
  EXPECT_EQ(h.dtype, NpyDtype::kFloat16);
  ASSERT_EQ(h.shape.size(), 2u);
  EXPECT_EQ(h.shape[0], map_.features().count());
  EXPECT_EQ(h.shape[1], 8u);
  EXPECT_EQ(h.data_offset % 64, 0u);
}

TEST_F(MapIo, SavingWithoutFeaturesRemovesStaleFiles)
{
  E2Map plain;
  ASSERT_EQ(plain.create(map_.geometry(), map_.occupancy(), EmotionConfig()), "");
  ASSERT_TRUE(saveMap(plain, dir_ + "/map").ok);
  EXPECT_FALSE(exists(dir_ + "/map/features.npy"));
  EXPECT_FALSE(exists(dir_ + "/map/labels.npy"));
  E2Map loaded;
  ASSERT_TRUE(loadMap(dir_ + "/map", EmotionConfig(), loaded).ok);
  EXPECT_EQ(loaded.features().dim(), 0);
  EXPECT_EQ(loaded.emotion().field(), plain.emotion().field());
}

TEST_F(MapIo, MissingFile)
{
  std::remove((dir_ + "/map/emotion_cells.npy").c_str());
  expectLoadFails("emotion_cells.npy", "missing file");
}

TEST_F(MapIo, MissingHeader)
{
  std::remove((dir_ + "/map/e2map.yaml").c_str());
  expectLoadFails("e2map.yaml", "missing file");
}

TEST_F(MapIo, MissingFeatures)
{
  std::remove((dir_ + "/map/features.npy").c_str());
  expectLoadFails("features.npy", "missing file");
}

TEST_F(MapIo, BadYaml)
{
  writeText(dir_ + "/map/e2map.yaml", "format: e2map\nversion: [1\nresolution: : :\n");
  expectLoadFails("e2map.yaml", "bad YAML");
}

TEST_F(MapIo, NegativeResolution)
{
  editHeader("resolution: 0.05", "resolution: -0.05");
  expectLoadFails("e2map.yaml", "resolution must be finite and > 0");
}

TEST_F(MapIo, WrongShape)
{
  const std::size_t n = map_.emotion().count();
  std::vector<float> raw(3 * (n + 1), 0.1f);
  ASSERT_EQ(writeNpy(dir_ + "/map/emotion.npy", NpyDtype::kFloat32, {n + 1, 3}, raw), "");
  expectLoadFails("emotion.npy", "wrong shape");
}

TEST_F(MapIo, WrongDtype)
{
  const std::size_t n = map_.emotion().count();
  std::vector<uint16_t> raw(3 * n, 0);
  ASSERT_EQ(writeNpy(dir_ + "/map/emotion.npy", NpyDtype::kFloat16, {n, 3}, raw), "");
  expectLoadFails("emotion.npy", "wrong dtype <f2, expected <f4");
}

TEST_F(MapIo, TruncatedFile)
{
  truncateFile("features.npy", 10);
  expectLoadFails("features.npy", "truncated");
}

TEST_F(MapIo, TruncatedPgm)
{
  truncateFile("occupancy.pgm", 40);
  expectLoadFails("occupancy.pgm", "truncated PGM");
}

TEST_F(MapIo, PgmSizeDiffersFromHeader)
{
  editHeader("width: 40", "width: 41");
  expectLoadFails("occupancy.pgm", "wrong shape 40 x 30");
}

TEST_F(MapIo, EmotionCellsInconsistentWithOccupancy)
{
  std::vector<int32_t> cells = map_.emotion().cells();
  cells.back() += 1;
  ASSERT_EQ(writeNpy(dir_ + "/map/emotion_cells.npy", NpyDtype::kInt32, {cells.size()}, cells), "");
  expectLoadFails("emotion_cells.npy", "inconsistent with occupancy.pgm");
}

TEST_F(MapIo, FeatureDimensionDiffersFromHeader)
{
  editHeader("feature_dim: 8", "feature_dim: 9");
  expectLoadFails("features.npy", "wrong shape");
}

TEST_F(MapIo, LabelWithoutName)
{
  std::vector<uint16_t> labels = map_.labels();
  labels[5] = 7;
  ASSERT_EQ(writeNpy(dir_ + "/map/labels.npy", NpyDtype::kUint16, {30, 40}, labels), "");
  expectLoadFails("labels.npy", "label id 7");
}

TEST_F(MapIo, NotANpyFile)
{
  writeText(dir_ + "/map/emotion.npy", "hello, I am not an array");
  expectLoadFails("emotion.npy", "bad magic");
}

TEST_F(MapIo, BadEmotionValue)
{
  const std::size_t n = map_.emotion().count();
  std::vector<float> raw(3 * n, 0.1f);
  raw[3] = -0.5f;  // sigma_x of entry 1
  ASSERT_EQ(writeNpy(dir_ + "/map/emotion.npy", NpyDtype::kFloat32, {n, 3}, raw), "");
  expectLoadFails("emotion.npy", "sigma of entry 1");
}

TEST_F(MapIo, WithoutEmotionFilesTheEmotionIsInitialised)
{
  // A map builder may write no emotion arrays: then sigma0 and w = 1 / N_val from the header.
  std::remove((dir_ + "/map/emotion.npy").c_str());
  std::remove((dir_ + "/map/emotion_cells.npy").c_str());
  std::string h = readText(dir_ + "/map/e2map.yaml");
  h.replace(h.find("encoder: "), h.find('\n', h.find("encoder: ")) - h.find("encoder: "), "encoder: null");
  writeText(dir_ + "/map/e2map.yaml", h);
  E2Map loaded;
  const IoResult r = loadMap(dir_ + "/map", EmotionConfig(), loaded);
  ASSERT_TRUE(r.ok) << r.message;
  E2Map fresh;
  ASSERT_EQ(fresh.create(map_.geometry(), map_.occupancy(), EmotionConfig()), "");
  EXPECT_EQ(loaded.emotion().field(), fresh.emotion().field());
  EXPECT_EQ(loaded.encoder(), "");
  EXPECT_EQ(loaded.features().halfData(), map_.features().halfData());
}

TEST_F(MapIo, OnlyOneEmotionFile)
{
  std::remove((dir_ + "/map/emotion.npy").c_str());
  expectLoadFails("emotion.npy", "missing file");
}

TEST_F(MapIo, MapServerImport)
{
  // 4 x 3 image, first row = top of the map (iy = 2).
  PgmImage img;
  img.width = 4;
  img.height = 3;
  img.pixels = {0, 254, 205, 100,   // top row: occupied, free, unknown, p = 0.608 -> unknown
                50, 254, 254, 254,  // p = 0.804 -> occupied
                254, 254, 254, 0};
  ASSERT_TRUE(writePgm(dir_ + "/plain.pgm", img).ok);
  writeText(dir_ + "/plain.yaml",
            "image: plain.pgm\nresolution: 0.1\norigin: [1.0, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
            "free_thresh: 0.196\n");
  OccupancyMap occ;
  IoResult r = loadMapServerYaml(dir_ + "/plain.yaml", occ);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(occ.geometry.width(), 4);
  EXPECT_EQ(occ.geometry.height(), 3);
  EXPECT_DOUBLE_EQ(occ.geometry.originX(), 1.0);
  EXPECT_DOUBLE_EQ(occ.geometry.originY(), -2.0);
  const std::vector<int8_t> expected = {kFreeCell,     kFreeCell, kFreeCell,    kOccupiedCell,   // iy = 0
                                        kOccupiedCell, kFreeCell, kFreeCell,    kFreeCell,       // iy = 1
                                        kOccupiedCell, kFreeCell, kUnknownCell, kUnknownCell};   // iy = 2
  EXPECT_EQ(occ.occupancy, expected);

  // negate: p = v / 255.
  writeText(dir_ + "/neg.yaml", "image: plain.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 1\n");
  ASSERT_TRUE(loadMapServerYaml(dir_ + "/neg.yaml", occ).ok);
  EXPECT_EQ(occ.occupancy[0], kOccupiedCell);  // 254 -> p = 0.996
  EXPECT_EQ(occ.occupancy[3], kFreeCell);      // 0 -> p = 0
  EXPECT_EQ(occ.occupancy[8], kFreeCell);      // 0
  EXPECT_EQ(occ.occupancy[10], kOccupiedCell); // 205 -> p = 0.804

  // As a starting E2Map: no features, emotion from the occupied cells.
  E2Map map;
  r = loadMap(dir_ + "/plain.yaml", EmotionConfig(), map);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(map.occupiedCount(), 3u);
  EXPECT_EQ(map.features().dim(), 0);
  EXPECT_FLOAT_EQ(map.emotion().gaussian(0).sigma_x, 0.141421f);

  // Bad map_server YAMLs.
  OccupancyMap untouched = occ;
  writeText(dir_ + "/bad1.yaml", "image: plain.pgm\nresolution: -0.1\norigin: [0, 0, 0]\n");
  r = loadMapServerYaml(dir_ + "/bad1.yaml", occ);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("resolution"), std::string::npos);
  writeText(dir_ + "/bad2.yaml", "image: nothere.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  r = loadMapServerYaml(dir_ + "/bad2.yaml", occ);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("nothere.pgm: missing file"), std::string::npos) << r.message;
  writeText(dir_ + "/bad3.yaml", "image: plain.pgm\nresolution: 0.1\norigin: [0, 0, 0.5]\n");
  EXPECT_FALSE(loadMapServerYaml(dir_ + "/bad3.yaml", occ).ok);
  writeText(dir_ + "/bad4.yaml", "image: plain.pgm\nresolution: 0.1\n");
  r = loadMapServerYaml(dir_ + "/bad4.yaml", occ);
  EXPECT_NE(r.message.find("missing key 'origin'"), std::string::npos) << r.message;
  writeText(dir_ + "/bad5.yaml", "image: plain.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nfree_thresh: 0.9\n");
  EXPECT_FALSE(loadMapServerYaml(dir_ + "/bad5.yaml", occ).ok);
  EXPECT_EQ(occ.occupancy, untouched.occupancy);
  r = loadMap(dir_ + "/nothing.yaml", EmotionConfig(), map);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(map.occupiedCount(), 3u);
}

TEST_F(MapIo, AsciiPgm)
{
  writeText(dir_ + "/a.pgm", "P2\n# comment\n3 2\n15\n0 15 7\n15 15 0\n");
  PgmImage img;
  const IoResult r = readPgm(dir_ + "/a.pgm", img);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(img.pixels, (std::vector<uint8_t>{0, 255, 119, 255, 255, 0}));  // scaled to 0..255
  writeText(dir_ + "/b.pgm", "P6\n3 2\n255\n");
  EXPECT_FALSE(readPgm(dir_ + "/b.pgm", img).ok);
}

TEST_F(MapIo, MapServerOwnValues)
{
  // map_server's own OccupancyGrid values (what the costmap's static layer reads) per mode.
  // 4 x 2 image; first row = top of the map (iy = 1).
  PgmImage img;
  img.width = 4;
  img.height = 2;
  img.pixels = {0, 128, 205, 254,   // p = 1.0, 0.498, 0.196078 (> free_thresh 0.196), 0.004
                77, 100, 101, 49};  // p = 0.698, 0.608, 0.604, 0.808
  ASSERT_TRUE(writePgm(dir_ + "/v.pgm", img).ok);
  const std::string keys = "image: v.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n";
  writeText(dir_ + "/trinary.yaml", keys);
  writeText(dir_ + "/scale.yaml", keys + "mode: scale\n");
  writeText(dir_ + "/raw.yaml", keys + "mode: raw\n");
  const std::vector<int8_t> trinary = {100, -1, -1, 100, 100, -1, -1, 0};
  OccupancyMap occ;
  ASSERT_TRUE(loadMapServerYaml(dir_ + "/trinary.yaml", occ, MapServerValues::kOccupancyGrid).ok);
  EXPECT_EQ(occ.occupancy, trinary);
  // scale: round(99 * (p - 0.196) / (0.65 - 0.196)) between the thresholds
  ASSERT_TRUE(loadMapServerYaml(dir_ + "/scale.yaml", occ, MapServerValues::kOccupancyGrid).ok);
  EXPECT_EQ(occ.occupancy, (std::vector<int8_t>{100, 90, 89, 100, 100, 66, 0, 0}));
  ASSERT_TRUE(loadMapServerYaml(dir_ + "/scale.yaml", occ).ok);  // E2Map occupancy: trinary
  EXPECT_EQ(occ.occupancy, trinary);
  // raw: the pixel value, > 100 unknown; as E2Map occupancy >= 50 occupied
  ASSERT_TRUE(loadMapServerYaml(dir_ + "/raw.yaml", occ, MapServerValues::kOccupancyGrid).ok);
  EXPECT_EQ(occ.occupancy, (std::vector<int8_t>{77, 100, -1, 49, 0, -1, -1, -1}));
  ASSERT_TRUE(loadMapServerYaml(dir_ + "/raw.yaml", occ).ok);
  EXPECT_EQ(occ.occupancy, (std::vector<int8_t>{100, 100, -1, 0, 0, -1, -1, -1}));

  // negate flips black and white: p = v / 255
  writeText(dir_ + "/neg.yaml", keys + "negate: 1\n");
  ASSERT_TRUE(loadMapServerYaml(dir_ + "/neg.yaml", occ, MapServerValues::kOccupancyGrid).ok);
  EXPECT_EQ(occ.occupancy, (std::vector<int8_t>{-1, -1, -1, 0, 0, -1, 100, 100}));

  // Another image decoder (the static layer's OpenCV one) takes the resolved image path.
  std::string asked;
  const MapImageReader fixed = [&asked, &img](const std::string& path, PgmImage& out) {
    asked = path;
    out = img;
    return IoResult::success();
  };
  writeText(dir_ + "/png.yaml", "image: v.png\nresolution: 0.1\norigin: [0, 0, 0]\n");
  ASSERT_TRUE(loadMapServerYaml(dir_ + "/png.yaml", occ, MapServerValues::kOccupancyGrid, fixed).ok);
  EXPECT_EQ(asked, dir_ + "/v.png");
  EXPECT_EQ(occ.occupancy, trinary);

  // Failures leave the map untouched: a decoder's error, a decoder's inconsistent image,
  // malformed YAML, a missing YAML.
  const MapImageReader failing = [](const std::string& path, PgmImage&) {
    return IoResult::failure("cannot read map image '" + path + "'");
  };
  IoResult r = loadMapServerYaml(dir_ + "/png.yaml", occ, MapServerValues::kOccupancyGrid, failing);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("cannot read map image '" + dir_ + "/v.png'"), std::string::npos) << r.message;
  const MapImageReader inconsistent = [](const std::string&, PgmImage& out) {
    out.width = 3;
    out.height = 3;
    out.pixels.assign(8, 0);
    return IoResult::success();
  };
  r = loadMapServerYaml(dir_ + "/png.yaml", occ, MapServerValues::kOccupancyGrid, inconsistent);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("image size does not match its pixels"), std::string::npos) << r.message;
  writeText(dir_ + "/broken.yaml", "resolution: [\n");
  EXPECT_FALSE(loadMapServerYaml(dir_ + "/broken.yaml", occ, MapServerValues::kOccupancyGrid).ok);
  r = loadMapServerYaml(dir_ + "/missing.yaml", occ, MapServerValues::kOccupancyGrid);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("missing.yaml"), std::string::npos) << r.message;
  EXPECT_EQ(occ.occupancy, trinary);
  EXPECT_EQ(occ.info.image_path, dir_ + "/v.png");
}

TEST_F(MapIo, SampleRoomMapAndLabels)
{
  const std::string room = std::string(E2MAP_SOURCE_ROOT) + "/config/maps/room";
  OccupancyMap occ;
  ASSERT_TRUE(loadMapServerYaml(room + "/room.yaml", occ, MapServerValues::kOccupancyGrid).ok);
  EXPECT_EQ(occ.occupancy[0], 100);  // the outer wall's corner cell
  E2Map map;
  IoResult r = loadMap(room + "/room.yaml", EmotionConfig(), map);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(map.geometry().width(), 160);
  EXPECT_EQ(map.geometry().height(), 160);
  EXPECT_DOUBLE_EQ(map.geometry().resolution(), 0.05);
  EXPECT_EQ(map.occupiedCount(), 3048u);
  r = loadObjectLabels(room + "/objects.yaml", map);
  ASSERT_TRUE(r.ok) << r.message;
  ASSERT_EQ(map.labelNames().size(), 11u);
  EXPECT_EQ(map.labelNames()[1], "door");
  std::size_t door = 0;
  for (uint16_t l : map.labels())
    door += l == map.labelId("door") ? 1 : 0;
  EXPECT_EQ(door, 36u);
  // Saved and loaded again as an E2Map directory.
  ASSERT_TRUE(saveMap(map, dir_ + "/room").ok);
  E2Map back;
  ASSERT_TRUE(loadMap(dir_ + "/room", EmotionConfig(), back).ok);
  expectSameMap(map, back);
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
