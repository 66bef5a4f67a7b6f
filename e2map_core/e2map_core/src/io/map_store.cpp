// The experience store of a map directory (include/e2map_core/io/map_store.hpp).
#include <e2map_core/io/map_store.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "io/fs.hpp"
#include "io/manifest.hpp"

namespace e2map
{
namespace
{
/// True for `<format file or e2map.yaml>.tmp.XXXXXX`.
bool isFormatTemporary(const std::string& name)
{
  const std::size_t t = name.rfind(".tmp.");
  if (t == std::string::npos || name.size() != t + 11)
    return false;
  const std::string base = name.substr(0, t);
  int g = 0;
  return base == "e2map.yaml" || io::isFormatFile(base, g);
}
}  // namespace

MapStore::~MapStore()
{
  close();
}

Status MapStore::open(const std::string& dir, const MapLoadInfo* loaded)
{
  close();
  Status r = io::makeDirs(dir);
  if (!r.ok())
    return r;
  const std::string lock_path = io::joinPath(dir, ".e2map.lock");
  const int fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT, 0644);
  if (fd < 0)
    return Status::failure(ErrorCode::kIoError, lock_path + ": cannot open (" + std::strerror(errno) + ")");
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0)
  {
    const std::string e = std::strerror(errno);
    ::close(fd);
    return Status::failure(ErrorCode::kIoError,
                           dir + ": another process keeps its experience in this map directory (" + e + ")");
  }
  lock_fd_ = fd;
  dir_ = dir;
  for (const std::string& n : io::listDir(dir))
    if (isFormatTemporary(n))
      std::remove(io::joinPath(dir, n).c_str());
  events_ = loaded ? loaded->events : 0;
  records_ = 0;
  needs_generation_ = loaded == nullptr || loaded->version < 2 || loaded->journal_path.empty();
  if (needs_generation_)
    return Status::success();
  r = journal_.open(loaded->journal_path, loaded->journal_valid_bytes);
  if (!r.ok())
  {
    needs_generation_ = true;  // the first persist writes a generation instead
    return r;
  }
  records_ = loaded->journal_records;
  return Status::success();
}

Status MapStore::persist(const E2Map& map, JournalRecord record)
{
  if (!isOpen())
    return Status::failure(ErrorCode::kIoError, "no map directory to persist to");
  record.seq = ++events_;
  if (needs_generation_)
    return compact(map);
  const Status r = journal_.append(journalLine(record));
  if (!r.ok())
  {
    needs_generation_ = true;
    return r;
  }
  ++records_;
  return r;
}

Status MapStore::compact(const E2Map& map)
{
  if (!isOpen())
    return Status::failure(ErrorCode::kIoError, "no map directory to save to");
  SaveOptions options;
  options.events = static_cast<int64_t>(events_);
  SaveInfo info;
  Status r = saveMap(map, dir_, options, &info);
  if (!r.ok())
  {
    needs_generation_ = true;
    return r;
  }
  records_ = 0;
  const Status j = journal_.open(info.journal_path, 0);
  needs_generation_ = !j.ok();
  return j.ok() ? r : j;
}

void MapStore::close()
{
  journal_.close();
  if (lock_fd_ >= 0)
    ::close(lock_fd_);  // releases the flock
  lock_fd_ = -1;
  dir_.clear();
}

}  // namespace e2map
