// Damaged maps: a generated corpus of truncated, bit-flipped and empty versions of every
// file of a version-2 map directory (header/manifest, occupancy YAML and PGM, every .npy,
// the journal). Each must either fail to load with a message naming the damaged file
// (leaving the target map unchanged), or load as a documented recovery: a torn journal
// tail dropped with a warning (or cut exactly at a record boundary), i.e. the map of an
// earlier point of its own history, or the intact map (damage that lost no data, e.g. in
// the header's checksum line). Never a crash, never a different map.
#include <gtest/gtest.h>

#include <random>

#include <e2map_core/map_io.hpp>

#include "journal_test_helpers.hpp"
#include "map_io_test_helpers.hpp"

using namespace e2map;
using namespace e2map::test;

namespace
{
constexpr int kEvents = 5;       // events of the map: 1 in its snapshot, 4 in its journal
constexpr int kFlips = 22;       // bit flips per file
constexpr unsigned kSeed = 11u;  // of the flip positions

/// One damaged variant of one file.
struct Variant
{
  std::string file;
  std::string bytes;
  std::string what;
};

/// The variants of a file: empty, cut at several lengths, and bits flipped.
std::vector<Variant> variantsOf(const std::string& name, const std::string& data, std::mt19937& rng)
{
  std::vector<Variant> out;
  out.push_back({name, "", "empty"});
  for (std::size_t cut : {std::size_t(1), data.size() / 4, data.size() / 2, data.size() - 9, data.size() - 1})
    if (cut < data.size())
      out.push_back({name, data.substr(0, cut), "cut to " + std::to_string(cut) + " bytes"});
  std::uniform_int_distribution<std::size_t> pos(0, data.size() - 1);
  std::uniform_int_distribution<int> bit(0, 7);
  for (int k = 0; k < kFlips; ++k)
  {
    const std::size_t p = k == 0 ? 0 : (k == 1 ? data.size() - 1 : pos(rng));
    const int b = bit(rng);
    std::string d = data;
    d[p] = static_cast<char>(d[p] ^ (1 << b));
    out.push_back({name, d, "bit " + std::to_string(b) + " of byte " + std::to_string(p) + " flipped"});
  }
  return out;
}
}  // namespace

TEST(MapCorpus, DamagedFilesFailNamingTheFileOrLoadAnEarlierStateOfTheMap)
{
  const std::string tmp = makeTempDir();
  const std::string base = tmp + "/base", work = tmp + "/work";
  // The map and the field after each of its events (states[k] = after k events).
  E2Map map = sampleMap();
  std::vector<std::vector<float>> states{map.emotion().field()};
  {
    MapStore store;
    ASSERT_TRUE(store.open(base, nullptr).ok());
    for (int k = 0; k < kEvents; ++k)
    {
      applyAndPersist(map, store, k);
      states.push_back(map.emotion().field());
    }
  }
  std::vector<std::string> files;
  for (const char* f : {"e2map.yaml", "occupancy.yaml", "occupancy.pgm", "features.npy", "feature_cells.npy",
                        "emotion.npy", "emotion_cells.npy", "labels.npy", "journal.g1.log"})
  {
    ASSERT_TRUE(exists(base + "/" + f)) << f;
    files.push_back(f);
  }
  std::mt19937 rng(kSeed);
  std::size_t variants = 0, refused = 0, recovered = 0;
  for (const std::string& f : files)
  {
    for (const Variant& v : variantsOf(f, readText(base + "/" + f), rng))
    {
      removeTree(work);
      ASSERT_EQ(system(("cp -r '" + base + "' '" + work + "'").c_str()), 0);
      writeText(work + "/" + v.file, v.bytes);
      ++variants;
      E2Map into = sampleMap();
      const std::vector<float> untouched = into.emotion().field();
      MapLoadInfo info;
      const Status r = loadE2MapDirectory(work, into, &info);
      const std::string where = v.file + " " + v.what + ": " + r.message;
      if (!r.ok())
      {
        ++refused;
        EXPECT_NE(r.message.find(v.file), std::string::npos) << where;
        EXPECT_EQ(into.emotion().field(), untouched) << where;
        continue;
      }
      // Loaded: the map is one of its own past states, an earlier one only for a damaged
      // journal (a damaged checksum line of the header, say, loads the intact map).
      ++recovered;
      ASSERT_LE(info.events, static_cast<uint64_t>(kEvents)) << where;
      EXPECT_TRUE(info.events == kEvents || v.file == "journal.g1.log") << where;
      EXPECT_EQ(into.emotion().field(), states[info.events]) << where;
      EXPECT_TRUE(info.events == kEvents || !info.warning.empty() || v.bytes.empty() || v.bytes.back() == '\n')
          << where;
      EXPECT_TRUE(into.geometry() == map.geometry()) << where;  // and otherwise the same map
      EXPECT_EQ(into.occupancy(), map.occupancy()) << where;
      EXPECT_EQ(into.labels(), map.labels()) << where;
      EXPECT_EQ(into.features().halfData(), map.features().halfData()) << where;
    }
  }
  EXPECT_GE(variants, 200u);
  std::printf("corpus: %zu damaged variants of %zu files: %zu refused naming the file, %zu loaded an earlier "
              "state or the intact map\n",
              variants, files.size(), refused, recovered);
  removeTree(tmp);
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
