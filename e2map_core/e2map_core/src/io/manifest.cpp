#include "io/manifest.hpp"

#include <cstdlib>
#include <sstream>
#include <utility>

#include "io/fs.hpp"
#include "io/yaml_fields.hpp"

namespace e2map
{
namespace io
{
namespace
{
/// (role, stem, extension) of every file of the format.
struct Role
{
  const char* role;
  const char* stem;
  const char* ext;
};
constexpr Role kRoles[] = {
    {"occupancy_yaml", "occupancy", "yaml"},
    {"occupancy_pgm", "occupancy", "pgm"},
    {"emotion", "emotion", "npy"},
    {"emotion_cells", "emotion_cells", "npy"},
    {"features", "features", "npy"},
    {"feature_cells", "feature_cells", "npy"},
    {"labels", "labels", "npy"},
};

const Role* findRole(const std::string& role)
{
  for (const Role& r : kRoles)
    if (role == r.role)
      return &r;
  return nullptr;
}

Status invalid(const std::string& msg)
{
  return Status::failure(ErrorCode::kInvalidInput, msg);
}

/// "g<digits>" -> the number, else -1.
int parseGeneration(const std::string& s)
{
  if (s.size() < 2 || s[0] != 'g' || s.size() > 10)
    return -1;
  for (std::size_t i = 1; i < s.size(); ++i)
    if (s[i] < '0' || s[i] > '9')
      return -1;
  return std::atoi(s.c_str() + 1);
}

Status readEntry(const YAML::Node& n, const std::string& role, const std::string& path, FileEntry& e)
{
  const std::string where = path + ": files/" + role;
  if (!n.IsMap())
    return invalid(where + " must be a mapping {name, bytes, crc32}");
  std::string crc;
  Status r = getScalar(n, "name", e.name, path, true);
  if (r.ok())
    r = getScalar(n, "bytes", e.bytes, path, true);
  if (r.ok())
    r = getScalar(n, "crc32", crc, path, true);
  if (!r.ok())
    return invalid(r.message + " (in files/" + role + ")");
  int g = 0;
  if (!isFormatFile(e.name, g) || e.name.find('/') != std::string::npos)
    return invalid(where + ": '" + e.name + "' is not a file name of the map format");
  char* end = nullptr;
  const unsigned long v = std::strtoul(crc.c_str(), &end, 16);
  if (crc.size() != 8 || end == nullptr || *end != '\0')
    return invalid(where + ": crc32 must be 8 hex digits (got '" + crc + "')");
  e.crc = static_cast<uint32_t>(v);
  return Status::success();
}
}  // namespace

std::string Manifest::name(const std::string& role) const
{
  if (version < 2)
    return plainName(role);
  const auto it = files.find(role);
  return it == files.end() ? std::string() : it->second.name;
}

std::string plainName(const std::string& role)
{
  const Role* r = findRole(role);
  return r ? std::string(r->stem) + "." + r->ext : std::string();
}

std::string generationName(const std::string& role, int generation)
{
  const Role* r = findRole(role);
  return r ? std::string(r->stem) + ".g" + std::to_string(generation) + "." + r->ext : std::string();
}

std::string journalName(int generation)
{
  return "journal.g" + std::to_string(generation) + ".log";
}

bool isFormatFile(const std::string& name, int& generation)
{
  const std::size_t a = name.find('.'), b = name.rfind('.');
  if (a == std::string::npos)
    return false;
  const std::string stem = name.substr(0, a), ext = name.substr(b + 1);
  const std::string mid = a == b ? std::string() : name.substr(a + 1, b - a - 1);
  generation = mid.empty() ? 0 : parseGeneration(mid);
  if (generation < 0)
    return false;
  if (stem == "journal")
    return ext == "log" && generation > 0;
  for (const Role& r : kRoles)
    if (stem == r.stem && ext == r.ext)
      return true;
  return false;
}

Status readManifest(const YAML::Node& y, const std::string& path, Manifest& m)
{
  Status r = getScalar(y, "generation", m.generation, path, true);
  if (r.ok())
    r = getScalar(y, "events", m.events, path, true);
  if (r.ok())
    r = getScalar(y, "journal", m.journal, path, false);
  if (!r.ok())
    return r;
  int g = 0;
  if (m.generation < 1)
    return invalid(path + ": generation must be >= 1 (got " + std::to_string(m.generation) + ")");
  if (!m.journal.empty() && (!isFormatFile(m.journal, g) || m.journal.find('/') != std::string::npos))
    return invalid(path + ": journal '" + m.journal + "' is not a journal file name");
  const YAML::Node files = y["files"];
  if (!files || !files.IsMap())
    return invalid(path + ": missing key 'files' (a version-2 header lists its files)");
  for (const auto& kv : files)
  {
    const std::string role = kv.first.as<std::string>("");
    if (!findRole(role))
      return invalid(path + ": unknown file role '" + role + "' in 'files'");
    FileEntry e;
    r = readEntry(kv.second, role, path, e);
    if (!r.ok())
      return r;
    m.files[role] = e;
  }
  for (const char* need : {"occupancy_yaml", "occupancy_pgm", "emotion", "emotion_cells"})
    if (!m.files.count(need))
      return invalid(path + ": 'files' does not list '" + need + "'");
  return Status::success();
}

std::string manifestText(const Manifest& m)
{
  std::ostringstream os;
  os << "generation: " << m.generation << "\n"
     << "events: " << m.events << "\n"
     << "journal: " << yamlString(m.journal) << "\n"
     << "files:\n";
  for (const auto& kv : m.files)
    os << "  " << kv.first << ": {name: " << yamlString(kv.second.name) << ", bytes: " << kv.second.bytes
       << ", crc32: \"" << crcHex(kv.second.crc) << "\"}\n";
  return os.str();
}

std::string withChecksum(const std::string& text)
{
  return text + "checksum: \"" + crcHex(crc32Update(0, text.data(), text.size())) + "\"\n";
}

Status checkHeaderChecksum(const std::string& text, const std::string& path)
{
  const std::string key = "checksum: \"";
  const std::size_t line = text.rfind('\n', text.size() >= 2 ? text.size() - 2 : 0);
  const std::size_t start = line == std::string::npos ? 0 : line + 1;
  const std::string last = text.substr(start);
  if (last.compare(0, key.size(), key) != 0)
    return Status::success();  // edited by hand (or by a YAML tool): no checksum to check
  if (last.size() != key.size() + 10 || last.back() != '\n')
    return invalid(path + ": damaged header (its checksum line is cut or malformed)");
  const std::string want = last.substr(key.size(), 8);
  const std::string got = crcHex(crc32Update(0, text.data(), start));
  if (want != got)
    return invalid(path + ": damaged header (checksum " + got + ", the header says " + want + ")");
  return Status::success();
}

Status verifyFile(const std::string& dir, const FileEntry& e)
{
  const std::string path = joinPath(dir, e.name);
  uint32_t crc = 0;
  uint64_t bytes = 0;
  Status r = fileCrc32(path, crc, bytes);
  if (!r.ok())
    return r.code == ErrorCode::kNotFound ? Status::failure(r.code, path + ": missing file (listed in e2map.yaml)") : r;
  if (bytes != e.bytes)
    return invalid(path + ": damaged file (" + std::to_string(bytes) + " bytes, e2map.yaml lists " +
                   std::to_string(e.bytes) + ")");
  if (crc != e.crc)
    return invalid(path + ": damaged file (checksum " + crcHex(crc) + ", e2map.yaml lists " + crcHex(e.crc) + ")");
  return Status::success();
}

}  // namespace io
}  // namespace e2map
