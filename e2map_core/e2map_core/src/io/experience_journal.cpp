// The experience journal (include/e2map_core/io/experience_journal.hpp).
#include <e2map_core/io/experience_journal.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "io/fs.hpp"
#include "io/yaml_fields.hpp"

namespace e2map
{
namespace
{
Status invalid(const std::string& msg)
{
  return Status::failure(ErrorCode::kInvalidInput, msg);
}

void writeParams(std::ostringstream& os, const char* key, const std::vector<GaussianParams>& ps)
{
  os << ", " << key << ": [";
  for (std::size_t k = 0; k < ps.size(); ++k)
    os << (k ? ", " : "") << io::yamlDouble(ps[k].sigma_x) << ", " << io::yamlDouble(ps[k].sigma_y) << ", "
       << io::yamlDouble(ps[k].w);
  os << "]";
}

bool readParams(const YAML::Node& n, std::size_t count, std::vector<GaussianParams>& out)
{
  if (!n || !n.IsSequence() || n.size() != 3 * count)
    return false;
  out.resize(count);
  for (std::size_t k = 0; k < count; ++k)
    out[k] = GaussianParams{static_cast<float>(n[3 * k].as<double>()), static_cast<float>(n[3 * k + 1].as<double>()),
                            static_cast<float>(n[3 * k + 2].as<double>())};
  return true;
}

/// Parses one payload; "" or the problem.
std::string parsePayload(const std::string& payload, JournalRecord& r)
{
  try
  {
    const YAML::Node y = YAML::Load(payload);
    if (!y.IsMap())
      return "payload is not a mapping";
    r.seq = y["seq"].as<uint64_t>();
    r.stamp = y["stamp"].as<double>();
    r.frame = y["frame"].as<std::string>();
    r.x = y["x"].as<double>();
    r.y = y["y"].as<double>();
    r.score = y["score"].as<double>();
    r.object = y["object"].as<std::string>();
    r.cells = y["cells"].as<std::vector<int32_t>>();
    if (!readParams(y["before"], r.cells.size(), r.before) || !readParams(y["after"], r.cells.size(), r.after))
      return "before/after must hold 3 numbers per cell";
  }
  catch (const YAML::Exception& e)
  {
    return std::string("malformed payload (") + e.what() + ")";
  }
  return "";
}

/// Checks one line (without its '\n'); "" or the problem.
std::string parseLine(const std::string& line, JournalRecord& r)
{
  if (line.size() < 10 || line[8] != ' ')
    return "not a journal record";
  const std::string payload = line.substr(9);
  if (io::crcHex(io::crc32Update(0, payload.data(), payload.size())) != line.substr(0, 8))
    return "checksum mismatch";
  return parsePayload(payload, r);
}
}  // namespace

std::string journalLine(const JournalRecord& r)
{
  std::ostringstream os;
  os << "{seq: " << r.seq << ", stamp: " << io::yamlDouble(r.stamp) << ", frame: " << io::yamlString(r.frame)
     << ", x: " << io::yamlDouble(r.x) << ", y: " << io::yamlDouble(r.y) << ", score: " << io::yamlDouble(r.score)
     << ", object: " << io::yamlString(r.object) << ", cells: [";
  for (std::size_t k = 0; k < r.cells.size(); ++k)
    os << (k ? ", " : "") << r.cells[k];
  os << "]";
  writeParams(os, "before", r.before);
  writeParams(os, "after", r.after);
  os << "}";
  const std::string payload = os.str();
  return io::crcHex(io::crc32Update(0, payload.data(), payload.size())) + " " + payload + "\n";
}

Status readJournal(const std::string& path, uint64_t first_seq, JournalContents& out)
{
  out = JournalContents();
  if (!io::isFile(path))
    return Status::success();
  std::string data;
  Status st = io::readWholeFile(path, data);
  if (!st.ok())
    return st;
  std::size_t pos = 0;
  for (int line_no = 1; pos < data.size(); ++line_no)
  {
    const std::size_t nl = data.find('\n', pos);
    const bool last = nl == std::string::npos || nl + 1 == data.size();
    JournalRecord r;
    const std::string problem =
        nl == std::string::npos ? "cut before its end" : parseLine(data.substr(pos, nl - pos), r);
    if (!problem.empty() && last)
    {
      out.warning = path + ": torn last record (line " + std::to_string(line_no) + ", " + problem +
                    ") dropped: the event it held was never acknowledged";
      return Status::success();
    }
    if (!problem.empty())
      return invalid(path + ": damaged record at line " + std::to_string(line_no) + " (" + problem +
                     "; the records after it cannot be trusted; move the journal aside to load the snapshot "
                     "without its events)");
    if (r.seq != first_seq + out.records.size())
      return invalid(path + ": record at line " + std::to_string(line_no) + " has seq " + std::to_string(r.seq) +
                     ", expected " + std::to_string(first_seq + out.records.size()) + " (duplicated or lost record)");
    out.records.push_back(std::move(r));
    pos = nl + 1;
    out.valid_bytes = pos;
  }
  return Status::success();
}

Status applyJournalRecord(EmotionField& field, const JournalRecord& r, const std::string& where)
{
  std::vector<std::size_t> ks(r.cells.size());
  for (std::size_t i = 0; i < r.cells.size(); ++i)
  {
    const long k = r.cells[i] < 0 ? -1 : field.find(static_cast<std::size_t>(r.cells[i]));
    if (k < 0)
      return invalid(where + ": event " + std::to_string(r.seq) + " names cell " + std::to_string(r.cells[i]) +
                     ", which has no Gaussian");
    const GaussianParams& g = field.gaussian(static_cast<std::size_t>(k));
    const GaussianParams& b = r.before[i];
    if (g.sigma_x != b.sigma_x || g.sigma_y != b.sigma_y || g.w != b.w)
      return invalid(where + ": event " + std::to_string(r.seq) + " does not follow the map (cell " +
                     std::to_string(r.cells[i]) + " is not in the state the event found)");
    const GaussianParams& a = r.after[i];
    if (!(a.sigma_x > 0.0f) || !(a.sigma_y > 0.0f) || !(a.w >= 0.0f) || !std::isfinite(a.sigma_x) ||
        !std::isfinite(a.sigma_y) || !std::isfinite(a.w))
      return invalid(where + ": event " + std::to_string(r.seq) + " sets an invalid Gaussian on cell " +
                     std::to_string(r.cells[i]));
    ks[i] = static_cast<std::size_t>(k);
  }
  for (std::size_t i = 0; i < ks.size(); ++i)
    field.setGaussian(ks[i], r.after[i]);
  return Status::success();
}

JournalWriter::~JournalWriter()
{
  close();
}

Status JournalWriter::open(const std::string& path, uint64_t valid_bytes)
{
  close();
  const bool existed = io::isFile(path);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd < 0)
    return Status::failure(ErrorCode::kIoError, path + ": cannot open the journal (" + std::strerror(errno) + ")");
  const off_t end = ::lseek(fd, 0, SEEK_END);
  if (end < 0 || (static_cast<uint64_t>(end) > valid_bytes &&
                  (::ftruncate(fd, static_cast<off_t>(valid_bytes)) != 0 || ::fdatasync(fd) != 0)))
  {
    const std::string e = std::strerror(errno);
    ::close(fd);
    return Status::failure(ErrorCode::kIoError, path + ": cannot cut the journal's torn tail (" + e + ")");
  }
  if (!existed)
  {
    ::fsync(fd);
    io::syncDir(io::dirName(path));
  }
  fd_ = fd;
  size_ = std::min<uint64_t>(valid_bytes, static_cast<uint64_t>(end));
  path_ = path;
  return Status::success();
}

Status JournalWriter::append(const std::string& line)
{
  if (fd_ < 0)
    return Status::failure(ErrorCode::kIoError, "journal not open");
  const char* p = line.data();
  std::size_t left = line.size();
  int err = 0;
  while (left > 0 && err == 0)
  {
    const ssize_t w = ::write(fd_, p, left);
    if (w < 0 && errno != EINTR)
      err = errno;
    else if (w > 0)
    {
      p += w;
      left -= static_cast<std::size_t>(w);
    }
  }
  if (err == 0 && ::fdatasync(fd_) != 0)
    err = errno;
  if (err != 0)
  {
    if (::ftruncate(fd_, static_cast<off_t>(size_)) != 0)
      ::fdatasync(fd_);
    return Status::failure(ErrorCode::kIoError, path_ + ": journal write failed (" + std::strerror(err) + ")");
  }
  size_ += line.size();
  return Status::success();
}

void JournalWriter::close()
{
  if (fd_ >= 0)
    ::close(fd_);
  fd_ = -1;
}

}  // namespace e2map
