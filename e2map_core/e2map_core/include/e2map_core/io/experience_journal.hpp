#pragma once
// The experience journal of an E2Map directory (doc/e2map_format.md): one text line per
// accepted event, appended and fsynced before the event is acknowledged, replayed after
// the generation's snapshot on load. A line is `<crc32 of payload, 8 hex> <payload>\n`,
// the payload a one-line YAML flow mapping (seq, stamp, frame, x, y, score, object, cells,
// before, after). A torn last line (cut, or its checksum wrong) is dropped with a warning;
// a damaged line before the last is an error naming the file and the line.

#include <cstdint>
#include <string>
#include <vector>

#include <e2map_core/emotion_field.hpp>
#include <e2map_core/result.hpp>

namespace e2map
{

/// One accepted event: where and how strong, and the Gaussians it changed.
struct JournalRecord
{
  uint64_t seq = 0;                    ///< event number in the map's life (1, 2, ...), continuing across generations
  double stamp = 0.0;                  ///< time of the event [s since the epoch]
  std::string frame;                   ///< frame of the pose as given (x, y below are in the map frame)
  double x = 0.0;                      ///< robot position, map frame [m]
  double y = 0.0;                      ///< [m]
  double score = 0.0;                  ///< s_emo
  std::string object;                  ///< object label ("" = any)
  std::vector<int32_t> cells;          ///< linear indices of the changed Gaussians
  std::vector<GaussianParams> before;  ///< their parameters before the event
  std::vector<GaussianParams> after;   ///< and after
};

/// The journal line of a record (ends with '\n').
std::string journalLine(const JournalRecord& record);

/// A journal read back.
struct JournalContents
{
  std::vector<JournalRecord> records;
  uint64_t valid_bytes = 0;  ///< bytes of the complete records (a torn tail starts here)
  std::string warning;       ///< non-empty if a torn last record was dropped
};

/// Reads a journal whose first record must have seq `first_seq` (then +1 each). A missing
/// file is an empty journal. Fails naming the file and line on a damaged record before the
/// last, a seq out of order, or a malformed payload.
Status readJournal(const std::string& path, uint64_t first_seq, JournalContents& out);

/// Sets the record's `after` Gaussians on the field (no recompute). Fails, changing nothing,
/// if a cell has no Gaussian or its current parameters are not the record's `before`.
Status applyJournalRecord(EmotionField& field, const JournalRecord& record, const std::string& where);

/// Appends records to a journal file, each write followed by fdatasync.
class JournalWriter
{
public:
  JournalWriter() = default;
  ~JournalWriter();
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;

  /// Opens (creating it if missing) `path` for appending after its first `valid_bytes`
  /// bytes (a longer file is cut there: the torn tail of a crash).
  Status open(const std::string& path, uint64_t valid_bytes);
  /// Appends one line and fdatasyncs; on failure the file is cut back to its old end.
  Status append(const std::string& line);
  /// Closes the file.
  void close();
  /// True if a file is open.
  bool isOpen() const { return fd_ >= 0; }
  /// Path of the open file.
  const std::string& path() const { return path_; }

private:
  int fd_ = -1;
  uint64_t size_ = 0;
  std::string path_;
};

}  // namespace e2map
