#pragma once
// Filesystem helpers of the map I/O (private to e2map_core): paths, file tests, whole-file
// reads, and atomic writes (a unique temporary name next to the target, fsync, rename).
// Every message names the file.

#include <cstdint>
#include <string>
#include <vector>

#include <e2map_core/result.hpp>

namespace e2map
{
namespace io
{

/// `name` inside `dir` (`name` itself if absolute or `dir` is empty).
std::string joinPath(const std::string& dir, const std::string& name);
/// The folder of `path` ("." if it has none).
std::string dirName(const std::string& path);
/// True if `path` is an existing directory.
bool isDir(const std::string& path);
/// True if `path` is an existing regular file.
bool isFile(const std::string& path);
/// Creates `path` and its missing parents (mode 0755).
Status makeDirs(const std::string& path);
/// The whole content of a file; kNotFound "<path>: missing file" if it does not exist.
Status readWholeFile(const std::string& path, std::string& data);

/// A new, empty file `<path>.tmp.XXXXXX` (unique name, mode 0644) in `path`'s folder.
Status createTemporary(const std::string& path, std::string& tmp);
/// Writes `bytes` to an existing `tmp` file (truncating it) and fsyncs it.
Status writeSynced(const std::string& tmp, const std::string& bytes);
/// Renames `tmp` over `path` (removing `tmp` on failure).
Status renameInto(const std::string& tmp, const std::string& path);
/// fsyncs a directory (best effort: the renames in it become durable).
void syncDir(const std::string& dir);
/// Writes `bytes` to `path` atomically: unique temporary name, fsync, rename, fsync folder.
Status atomicWrite(const std::string& path, const std::string& bytes);

/// CRC-32 (IEEE 802.3, zlib's crc32) of `n` bytes continuing `crc` (0 for a first block).
uint32_t crc32Update(uint32_t crc, const void* data, std::size_t n);
/// CRC-32 and size of a whole file, read in blocks.
Status fileCrc32(const std::string& path, uint32_t& crc, uint64_t& bytes);
/// 8 lower-case hex digits of a CRC.
std::string crcHex(uint32_t crc);
/// Names of the entries of a directory (no "." and ".."); empty if it cannot be read.
std::vector<std::string> listDir(const std::string& dir);

}  // namespace io
}  // namespace e2map
