// The experience journal and the store of a map directory (io/experience_journal.hpp,
// io/map_store.hpp): durable events, replay, torn tails, compaction, set-atomic generations.
#include <gtest/gtest.h>

#include <fstream>

#include <e2map_core/map_io.hpp>

#include "e2map_test_helpers.hpp"
#include "journal_test_helpers.hpp"
#include "map_io_test_helpers.hpp"

using namespace e2map;
using namespace e2map::test;

namespace
{
class Store : public TempDirTest
{
protected:
  void SetUp() override
  {
    TempDirTest::SetUp();
    if (HasFatalFailure())
      return;
    map_ = sampleMap();
    map_dir_ = dir_ + "/map";
  }

  /// Loads the map directory; expects success and returns the map and what loading found.
  E2Map load(MapLoadInfo& info)
  {
    E2Map m;
    const Status r = loadE2MapDirectory(map_dir_, m, &info);
    EXPECT_TRUE(r.ok()) << r.message;
    return m;
  }

  std::string header() { return readText(map_dir_ + "/e2map.yaml"); }

  E2Map map_;
  std::string map_dir_;
};

void appendBytes(const std::string& path, const std::string& bytes)
{
  std::ofstream f(path, std::ios::binary | std::ios::app);
  f << bytes;
}
}  // namespace

TEST_F(Store, EveryPersistedEventIsInTheReloadedMap)
{
  MapStore store;
  ASSERT_TRUE(store.open(map_dir_, nullptr).ok());
  for (int k = 0; k < 6; ++k)
    applyAndPersist(map_, store, k);
  EXPECT_EQ(store.events(), 6u);
  EXPECT_EQ(store.journalRecords(), 5u);  // the first event wrote the directory's first generation
  MapLoadInfo info;
  const E2Map back = load(info);
  expectSameMap(map_, back);
  EXPECT_EQ(back.emotion().field(), map_.emotion().field());
  EXPECT_EQ(info.version, 2);
  EXPECT_EQ(info.generation, 1);
  EXPECT_EQ(info.snapshot_events, 1u);
  EXPECT_EQ(info.events, 6u);
  EXPECT_EQ(info.journal_records, 5u);
  EXPECT_TRUE(info.warning.empty());
}

TEST_F(Store, AnEventWritesKilobytesAndCompactionKeepsTheFeatures)
{
  MapStore store;
  ASSERT_TRUE(store.open(map_dir_, nullptr).ok());
  applyAndPersist(map_, store, 0);
  const std::string journal = map_dir_ + "/journal.g1.log";
  applyAndPersist(map_, store, 1);
  const std::string line = readText(journal);
  EXPECT_LT(line.size(), 4096u);  // one record: a few Gaussians before and after, not the map
  EXPECT_EQ(line.back(), '\n');
  const std::string features_before = readText(map_dir_ + "/features.npy");
  SaveInfo info;
  SaveOptions opt;
  opt.events = 2;
  ASSERT_TRUE(saveMap(map_, map_dir_, opt, &info).ok());
  EXPECT_EQ(info.generation, 2);
  EXPECT_LT(info.bytes_written, map_.features().halfData().size() * 2);  // the features were not rewritten
  const std::string h = header();
  EXPECT_NE(h.find("features: {name: \"features.npy\""), std::string::npos) << h;
  EXPECT_NE(h.find("emotion: {name: \"emotion.g2.npy\""), std::string::npos) << h;
  EXPECT_EQ(readText(map_dir_ + "/features.npy"), features_before);
  EXPECT_FALSE(exists(map_dir_ + "/emotion.npy"));  // the old generation's files are pruned
  EXPECT_FALSE(exists(journal));
  EXPECT_FALSE(hasTemporaryFiles(map_dir_));
  MapLoadInfo li;
  expectSameMap(map_, load(li));
  EXPECT_EQ(li.events, 2u);
}

TEST_F(Store, RestartContinuesTheJournal)
{
  {
    MapStore store;
    ASSERT_TRUE(store.open(map_dir_, nullptr).ok());
    for (int k = 0; k < 3; ++k)
      applyAndPersist(map_, store, k);
  }
  MapLoadInfo info;
  E2Map m = load(info);
  MapStore store;
  ASSERT_TRUE(store.open(map_dir_, &info).ok());
  for (int k = 3; k < 7; ++k)
    applyAndPersist(m, store, k);
  for (int k = 3; k < 7; ++k)
    ASSERT_TRUE(applyEvent(map_, testEvent(k)).ok());
  MapLoadInfo again;
  EXPECT_EQ(load(again).emotion().field(), map_.emotion().field());
  EXPECT_EQ(again.events, 7u);
  EXPECT_EQ(again.generation, 1);
}

TEST_F(Store, TornLastRecordIsDroppedWithAWarningAndCutOnReopen)
{
  E2Map before_last;
  {
    MapStore store;
    ASSERT_TRUE(store.open(map_dir_, nullptr).ok());
    for (int k = 0; k < 3; ++k)
      applyAndPersist(map_, store, k);
    before_last = map_;
  }
  // a crash in the middle of the fourth record's write
  const EventRequest ev = testEvent(3);
  const EventResult res = applyEvent(map_, ev);
  JournalRecord rec = recordOf(ev, res);
  rec.seq = 4;
  const std::string line = journalLine(rec);
  appendBytes(map_dir_ + "/journal.g1.log", line.substr(0, line.size() / 2));
  MapLoadInfo info;
  E2Map m = load(info);
  EXPECT_EQ(m.emotion().field(), before_last.emotion().field());
  EXPECT_EQ(info.events, 3u);
  EXPECT_NE(info.warning.find("torn last record"), std::string::npos) << info.warning;
  EXPECT_NE(info.warning.find("journal.g1.log"), std::string::npos) << info.warning;
  // a writer cuts the torn tail before appending
  MapStore store;
  ASSERT_TRUE(store.open(map_dir_, &info).ok());
  applyAndPersist(m, store, 3);
  MapLoadInfo again;
  EXPECT_EQ(load(again).emotion().field(), map_.emotion().field());
  EXPECT_EQ(again.events, 4u);
  EXPECT_TRUE(again.warning.empty());
}

TEST_F(Store, DamagedOrDuplicatedRecordsAreRefusedNamingTheJournal)
{
  {
    MapStore store;
    ASSERT_TRUE(store.open(map_dir_, nullptr).ok());
    for (int k = 0; k < 4; ++k)
      applyAndPersist(map_, store, k);
  }
  const std::string jp = map_dir_ + "/journal.g1.log";
  const std::string good = readText(jp);
  const std::size_t first_nl = good.find('\n');
  // a record applied twice
  writeText(jp, good.substr(0, first_nl + 1) + good);
  E2Map m;
  Status r = loadE2MapDirectory(map_dir_, m);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.message.find("journal.g1.log"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("duplicated or lost"), std::string::npos) << r.message;
  // a damaged record before the last
  std::string bad = good;
  bad[first_nl / 2] = bad[first_nl / 2] == '5' ? '6' : '5';
  writeText(jp, bad);
  r = loadE2MapDirectory(map_dir_, m);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.message.find("journal.g1.log: damaged record at line 1"), std::string::npos) << r.message;
  EXPECT_EQ(m.geometry().width(), 0);  // nothing loaded
}

TEST_F(Store, OneWriterPerDirectory)
{
  MapStore a, b;
  ASSERT_TRUE(a.open(map_dir_, nullptr).ok());
  const Status r = b.open(map_dir_, nullptr);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.message.find("another process"), std::string::npos) << r.message;
  a.close();
  EXPECT_TRUE(b.open(map_dir_, nullptr).ok());
}

TEST_F(Store, AVersionOneMapBecomesAGenerationKeepingItsFiles)
{
  // a version-1 directory (as the Python map builder writes it) served with autosave
  ASSERT_TRUE(saveMap(map_, map_dir_).ok());
  std::string h = header();
  h.replace(h.find("version: 2"), 10, "version: 1");
  writeText(map_dir_ + "/e2map.yaml", h.substr(0, h.find("generation: ")));
  MapLoadInfo info;
  E2Map m = load(info);
  EXPECT_EQ(info.version, 1);
  MapStore store;
  ASSERT_TRUE(store.open(map_dir_, &info).ok());
  applyAndPersist(m, store, 0);
  applyAndPersist(m, store, 1);
  EXPECT_NE(header().find("features: {name: \"features.npy\""), std::string::npos) << header();
  MapLoadInfo again;
  EXPECT_EQ(load(again).emotion().field(), m.emotion().field());
  EXPECT_EQ(again.events, 2u);
}

TEST_F(Store, ASaveOverAnotherMapSwitchesTheWholeSet)
{
  ASSERT_TRUE(saveMap(map_, map_dir_).ok());
  E2Map other;
  ASSERT_EQ(other.create(GridGeometry(0.1, 0.0, 0.0, 12, 9), std::vector<int8_t>(108, kOccupiedCell), EmotionConfig()),
            "");
  ASSERT_TRUE(saveMap(other, map_dir_).ok());
  E2Map back;
  ASSERT_TRUE(loadE2MapDirectory(map_dir_, back).ok());
  expectSameMap(other, back);
  for (const char* gone : {"features.npy", "feature_cells.npy", "labels.npy", "emotion.npy", "occupancy.pgm"})
    EXPECT_FALSE(exists(map_dir_ + "/" + gone)) << gone;
  EXPECT_TRUE(exists(map_dir_ + "/occupancy.g2.pgm"));
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
