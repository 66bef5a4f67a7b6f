#pragma once
// E2Map directories (e2map_core/doc/e2map_format.md): loading, saving, and the entry point
// that also takes a plain map_server YAML as a starting map. Every function returns a
// Status whose message names the file and the problem; on a failed load the output map is
// left unchanged. Saves are atomic (unique temporary files, fsync, rename, header last).

#include <cstdint>
#include <string>

#include <e2map_core/e2map.hpp>
#include <e2map_core/result.hpp>

namespace e2map
{

/// Loads an E2Map from an E2Map directory (or its e2map.yaml), or from a plain map_server
/// YAML (no features, emotion initialised from the occupied cells with `plain_config`).
/// The emotion config of an E2Map directory comes from its header. Map unchanged on error.
Status loadMap(const std::string& path, const EmotionConfig& plain_config, E2Map& map);

/// Loads an E2Map directory only (path = directory or its e2map.yaml). A version-2 map is
/// its current generation (every file checked against the header's checksums) with the
/// generation's journal replayed; a torn last journal record is dropped and said in the
/// message ("torn last record").
Status loadE2MapDirectory(const std::string& path, E2Map& map);

/// What loading an E2Map directory found besides the map.
struct MapLoadInfo
{
  int version = 0;                   ///< header version (1 or 2)
  int generation = 0;                ///< generation of the snapshot (0 for version 1)
  uint64_t snapshot_events = 0;      ///< events folded into the snapshot's arrays
  uint64_t events = 0;               ///< events in the loaded map (snapshot + journal)
  std::size_t journal_records = 0;   ///< records replayed from the journal
  std::string journal_path;          ///< the generation's journal ("" for version 1)
  uint64_t journal_valid_bytes = 0;  ///< bytes of its complete records (where the next one goes)
  std::string warning;               ///< a dropped torn last record ("" if none)
};

/// loadE2MapDirectory that also reports the generation and journal (info may be null).
Status loadE2MapDirectory(const std::string& path, E2Map& map, MapLoadInfo* info);

/// Saves an E2Map directory (created if missing) as a new generation: the files whose
/// content changed are written under unique temporary names `<name>.tmp.XXXXXX`, fsynced and
/// renamed to the generation's names (plain names in a directory without a map), unchanged
/// ones are kept; then e2map.yaml (version 2: the generation's files with sizes and CRC-32,
/// its empty journal, a checksum line) is renamed into place, the one atomic switch; files
/// of the format that it does not list are removed. A reader sees the old map or the new.
Status saveMap(const E2Map& map, const std::string& dir);

/// Options of saveMap.
struct SaveOptions
{
  /// Events folded into the saved arrays (the header's `events`); < 0 keeps the directory's count.
  int64_t events = -1;
};

/// What saveMap wrote.
struct SaveInfo
{
  int generation = 0;             ///< the new generation
  std::string journal_path;       ///< its (empty, not yet created) journal
  std::size_t bytes_written = 0;  ///< bytes of the files written (unchanged files are not)
};

/// saveMap with options; `info` (may be null) says what was written.
Status saveMap(const E2Map& map, const std::string& dir, const SaveOptions& options, SaveInfo* info);

/// Reads object labels for a map from a YAML with keys labels_image (an image of the map's
/// size, map_server row order: top row first; grey value k > 0 = label_names[k-1], 0 =
/// none) and label_names, as in the sample room's objects.yaml. Sets them on the map.
Status loadObjectLabels(const std::string& objects_yaml, E2Map& map);

/// True if `path` looks like an E2Map directory (or its e2map.yaml).
bool isE2MapPath(const std::string& path);

}  // namespace e2map
