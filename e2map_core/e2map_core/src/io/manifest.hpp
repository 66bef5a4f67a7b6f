#pragma once
// The manifest of a version-2 E2Map header (private to e2map_core, doc/e2map_format.md):
// which file holds each part of the current generation (with its size and CRC-32), the
// generation number, the events folded into it and its experience journal; and the
// header's own checksum line.

#include <cstdint>
#include <map>
#include <string>

#include <yaml-cpp/yaml.h>

#include <e2map_core/result.hpp>

namespace e2map
{
namespace io
{

/// One file of a generation: its name in the map directory, size and CRC-32.
struct FileEntry
{
  std::string name;
  uint64_t bytes = 0;
  uint32_t crc = 0;
};

/// What a header says about its files (version 1: the plain names, no checksums).
struct Manifest
{
  int version = 1;
  int generation = 0;                      ///< 0 for a version-1 map
  uint64_t events = 0;                     ///< events folded into this generation's arrays
  std::string journal;                     ///< journal file name ("" = none)
  std::map<std::string, FileEntry> files;  ///< role -> file (version 2 only)

  /// The file name of a role: the listed one (version 2; "" if not listed) or the plain one.
  std::string name(const std::string& role) const;
  /// True if version 2 lists the role (always true for version 1).
  bool has(const std::string& role) const { return version < 2 || files.count(role) > 0; }
};

/// Plain file name of a role ("emotion" -> "emotion.npy"); "" for an unknown role.
std::string plainName(const std::string& role);
/// File name of a role in generation g ("emotion" -> "emotion.g3.npy").
std::string generationName(const std::string& role, int generation);
/// Journal file name of generation g ("journal.g3.log").
std::string journalName(int generation);
/// True if `name` is a file of the map format (plain or generation name of a role, or a
/// journal); `generation` gets the number in the name (0 for a plain name).
bool isFormatFile(const std::string& name, int& generation);

/// Reads the version-2 keys (generation, events, journal, files) of a header node.
Status readManifest(const YAML::Node& y, const std::string& path, Manifest& m);
/// The YAML lines of a manifest (version-2 keys) to append to a header.
std::string manifestText(const Manifest& m);
/// `text` followed by its checksum line `checksum: "<crc32 of text>"`.
std::string withChecksum(const std::string& text);
/// Checks the last line `checksum: "..."` of a version-2 header against the bytes before it.
/// A header whose last line is no checksum line (edited by hand) is not checked.
Status checkHeaderChecksum(const std::string& text, const std::string& path);
/// Checks that a listed file exists with the listed size and CRC-32.
Status verifyFile(const std::string& dir, const FileEntry& e);

}  // namespace io
}  // namespace e2map
