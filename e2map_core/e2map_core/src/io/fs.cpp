#include "io/fs.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

namespace e2map
{
namespace io
{

std::string joinPath(const std::string& dir, const std::string& name)
{
  if (dir.empty() || (!name.empty() && name[0] == '/'))
    return name;
  return dir.back() == '/' ? dir + name : dir + "/" + name;
}

std::string dirName(const std::string& path)
{
  const std::size_t p = path.find_last_of('/');
  if (p == std::string::npos)
    return ".";
  return p == 0 ? "/" : path.substr(0, p);
}

bool isDir(const std::string& path)
{
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool isFile(const std::string& path)
{
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

Status makeDirs(const std::string& path)
{
  if (path.empty() || isDir(path))
    return Status::success();
  const std::string parent = dirName(path);
  if (parent != path)
  {
    Status r = makeDirs(parent);
    if (!r.ok())
      return r;
  }
  if (::mkdir(path.c_str(), 0755) != 0 && errno != EEXIST)
    return Status::failure(ErrorCode::kIoError, path + ": cannot create directory (" + std::strerror(errno) + ")");
  return Status::success();
}

Status readWholeFile(const std::string& path, std::string& data)
{
  if (!isFile(path))
    return Status::failure(ErrorCode::kNotFound, path + ": missing file");
  std::ifstream f(path, std::ios::binary);
  if (!f)
    return Status::failure(ErrorCode::kIoError, path + ": cannot open");
  std::ostringstream ss;
  ss << f.rdbuf();
  data = ss.str();
  return Status::success();
}

Status createTemporary(const std::string& path, std::string& tmp)
{
  std::string name = path + ".tmp.XXXXXX";
  std::vector<char> buf(name.begin(), name.end());
  buf.push_back('\0');
  const int fd = ::mkstemp(buf.data());
  if (fd < 0)
    return Status::failure(ErrorCode::kIoError,
                           path + ": cannot create a temporary file (" + std::strerror(errno) + ")");
  ::fchmod(fd, 0644);  // mkstemp makes 0600; saved maps are readable like any written file
  ::close(fd);
  tmp = buf.data();
  return Status::success();
}

Status writeSynced(const std::string& tmp, const std::string& bytes)
{
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_TRUNC);
  if (fd < 0)
    return Status::failure(ErrorCode::kIoError, tmp + ": cannot open (" + std::strerror(errno) + ")");
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0)
  {
    const ssize_t w = ::write(fd, p, left);
    if (w < 0)
    {
      if (errno == EINTR)
        continue;
      const std::string e = std::strerror(errno);
      ::close(fd);
      return Status::failure(ErrorCode::kIoError, tmp + ": write failed (" + e + ")");
    }
    p += w;
    left -= static_cast<std::size_t>(w);
  }
  if (::fsync(fd) != 0)
  {
    const std::string e = std::strerror(errno);
    ::close(fd);
    return Status::failure(ErrorCode::kIoError, tmp + ": fsync failed (" + e + ")");
  }
  if (::close(fd) != 0)
    return Status::failure(ErrorCode::kIoError, tmp + ": close failed (" + std::strerror(errno) + ")");
  return Status::success();
}

Status renameInto(const std::string& tmp, const std::string& path)
{
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
  {
    const std::string e = std::strerror(errno);
    std::remove(tmp.c_str());
    return Status::failure(ErrorCode::kIoError, path + ": rename from " + tmp + " failed (" + e + ")");
  }
  return Status::success();
}

void syncDir(const std::string& dir)
{
  const int fd = ::open(dir.c_str(), O_RDONLY);
  if (fd >= 0)
  {
    ::fsync(fd);
    ::close(fd);
  }
}

Status atomicWrite(const std::string& path, const std::string& bytes)
{
  std::string tmp;
  Status r = createTemporary(path, tmp);
  if (!r.ok())
    return r;
  r = writeSynced(tmp, bytes);
  if (!r.ok())
  {
    std::remove(tmp.c_str());
    return r;
  }
  r = renameInto(tmp, path);
  if (r.ok())
    syncDir(dirName(path));
  return r;
}

namespace
{
/// The reflected CRC-32 table of polynomial 0xEDB88320.
struct CrcTable
{
  uint32_t v[256];
  constexpr CrcTable() : v()
  {
    for (uint32_t i = 0; i < 256; ++i)
    {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k)
        c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      v[i] = c;
    }
  }
};
constexpr CrcTable kCrcTable;
}  // namespace

uint32_t crc32Update(uint32_t crc, const void* data, std::size_t n)
{
  const auto* p = static_cast<const unsigned char*>(data);
  uint32_t c = crc ^ 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i)
    c = kCrcTable.v[(c ^ p[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

Status fileCrc32(const std::string& path, uint32_t& crc, uint64_t& bytes)
{
  if (!isFile(path))
    return Status::failure(ErrorCode::kNotFound, path + ": missing file");
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0)
    return Status::failure(ErrorCode::kIoError, path + ": cannot open (" + std::strerror(errno) + ")");
  std::vector<char> buf(1 << 20);
  uint32_t c = 0;
  uint64_t total = 0;
  for (;;)
  {
    const ssize_t r = ::read(fd, buf.data(), buf.size());
    if (r < 0 && errno == EINTR)
      continue;
    if (r < 0)
    {
      const std::string e = std::strerror(errno);
      ::close(fd);
      return Status::failure(ErrorCode::kIoError, path + ": read failed (" + e + ")");
    }
    if (r == 0)
      break;
    c = crc32Update(c, buf.data(), static_cast<std::size_t>(r));
    total += static_cast<uint64_t>(r);
  }
  ::close(fd);
  crc = c;
  bytes = total;
  return Status::success();
}

std::string crcHex(uint32_t crc)
{
  char b[9];
  std::snprintf(b, sizeof(b), "%08x", crc);
  return b;
}

std::vector<std::string> listDir(const std::string& dir)
{
  std::vector<std::string> out;
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr)
    return out;
  while (const dirent* e = ::readdir(d))
  {
    const std::string n = e->d_name;
    if (n != "." && n != "..")
      out.push_back(n);
  }
  ::closedir(d);
  return out;
}

}  // namespace io
}  // namespace e2map
