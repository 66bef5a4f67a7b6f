#pragma once
// Helpers shared by the map I/O gtests (test_image_io, test_map_server_yaml,
// test_e2map_directory): temporary folders, small files, a sample map.

#include <gtest/gtest.h>

#include <e2map_core/event_update.hpp>
#include <e2map_core/map_io.hpp>

#include "e2map_test_helpers.hpp"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace e2map
{
namespace test
{
inline std::string makeTempDir()
{
  char tmpl[] = "/tmp/e2map_test_io_XXXXXX";
  const char* d = mkdtemp(tmpl);
  return d ? std::string(d) : std::string();
}

inline void removeTree(const std::string& dir)
{
  if (!dir.empty() && dir.rfind("/tmp/e2map_test_io_", 0) == 0)
    std::system(("rm -rf '" + dir + "'").c_str());
}

inline bool exists(const std::string& p)
{
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}

/// True if `dir` holds a temporary file of an unfinished atomic write (`*.tmp.*`).
inline bool hasTemporaryFiles(const std::string& dir)
{
  bool found = false;
  if (DIR* d = ::opendir(dir.c_str()))
  {
    while (const dirent* e = ::readdir(d))
      found = found || std::string(e->d_name).find(".tmp") != std::string::npos;
    ::closedir(d);
  }
  return found;
}

inline void writeText(const std::string& path, const std::string& text)
{
  std::ofstream f(path, std::ios::binary);
  f << text;
}

inline std::string readText(const std::string& path)
{
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// A 40 x 30 map with walls, two labels, features on some cells and one event applied.
inline E2Map sampleMap()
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

inline void expectSameMap(const E2Map& a, const E2Map& b)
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
  expectSameEmotion(a, b);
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

/// A gtest fixture with a fresh temporary folder `dir_`, removed after the test.
class TempDirTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    dir_ = makeTempDir();
    ASSERT_FALSE(dir_.empty());
  }
  void TearDown() override { removeTree(dir_); }

  std::string dir_;
};

}  // namespace test
}  // namespace e2map
