#pragma once
// The map directory a server keeps its experience in (doc/e2map_format.md, "Experience
// journal"): every applied event is appended to the generation's journal and fdatasynced
// before it is acknowledged, and compaction folds the journal into a new generation (only
// the files that changed are written: an event-only compaction writes the emotion arrays and
// the header, kilobytes). One writer per directory: an exclusive flock on
// `<dir>/.e2map.lock` (released by the kernel when the process dies, even by SIGKILL).

#include <cstdint>
#include <string>

#include <e2map_core/e2map.hpp>
#include <e2map_core/io/e2map_directory.hpp>
#include <e2map_core/io/experience_journal.hpp>
#include <e2map_core/result.hpp>

namespace e2map
{

/// Durable experience of one map in one directory.
class MapStore
{
public:
  MapStore() = default;
  ~MapStore();
  MapStore(const MapStore&) = delete;
  MapStore& operator=(const MapStore&) = delete;

  /// Takes `dir` (created if missing) for the served map. `loaded` is what loading `dir`
  /// found if the served map is exactly that (then new events go to its journal); null if
  /// not (another source, or changed after loading: the first persist writes a generation).
  /// Removes temporaries left by a crashed writer. Fails if another process holds the lock.
  Status open(const std::string& dir, const MapLoadInfo* loaded);

  /// Makes one applied event of `map` durable: appends `record` (its seq set to events() + 1)
  /// and fdatasyncs, or writes a whole generation when the directory has none of this map
  /// yet or an earlier persist failed. On failure the event stays applied in memory and the
  /// next successful persist writes a generation that holds it.
  Status persist(const E2Map& map, JournalRecord record);

  /// Writes `map` as it is in memory as a new generation with an empty journal.
  Status compact(const E2Map& map);

  /// Releases the directory.
  void close();

  /// True between a successful open() and close().
  bool isOpen() const { return lock_fd_ >= 0; }
  /// The directory.
  const std::string& dir() const { return dir_; }
  /// Events of the map (persisted or not) since the directory's first generation.
  uint64_t events() const { return events_; }
  /// Records in the current journal.
  std::size_t journalRecords() const { return records_; }

private:
  std::string dir_;
  int lock_fd_ = -1;
  JournalWriter journal_;
  uint64_t events_ = 0;
  std::size_t records_ = 0;
  bool needs_generation_ = true;
};

}  // namespace e2map
