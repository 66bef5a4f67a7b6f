// e2map_server: keeping the experience on disk (the map store of the map directory: the
// journal of accepted updates and its compaction into snapshot generations). Split from
// e2map_server.cpp; the class is declared in e2map_core_ros/e2map_server.hpp.
#include <string>

#include <ros/ros.h>

#include "e2map_core_ros/e2map_server.hpp"

namespace e2map
{
std::string E2MapServer::defaultSaveDir() const
{
  if (!config_.autosave_path.empty())
  {
    return config_.autosave_path;
  }
  return source_is_e2map_ ? map_source_ : std::string();
}

void E2MapServer::openStore(const MapLoadInfo* loaded)
{
  store_.close();
  const std::string dir = defaultSaveDir();
  if (!config_.autosave || dir.empty())
  {
    return;
  }
  const Status r = store_.open(dir, loaded);
  if (!r.ok())
  {
    ROS_ERROR("e2map_server: cannot keep the experience in '%s': %s", dir.c_str(), r.message.c_str());
  }
}

std::string E2MapServer::autosave()
{
  if (!config_.autosave)
  {
    return "";
  }
  const std::string dir = defaultSaveDir();
  if (dir.empty())
  {
    return "autosave skipped: the map came from a map_server yaml and ~autosave_path is empty";
  }
  const Status r = store_.isOpen() ? store_.compact(*map_) : Status::failure(ErrorCode::kIoError, "store not open");
  if (!r.ok())
  {
    ROS_ERROR("e2map_server: autosave to '%s' failed: %s", dir.c_str(), r.message.c_str());
    return "autosave to '" + dir + "' failed: " + r.message;
  }
  return "";
}

std::string E2MapServer::persistEvent(const EventResult& result, const EventRequest& ev,
                                      const e2map_msgs::UpdateEmotion::Request& req)
{
  if (!config_.autosave)
  {
    return "not persisted: ~autosave is off";
  }
  if (defaultSaveDir().empty())
  {
    return "not persisted: the map came from a map_server yaml and ~autosave_path is empty";
  }
  if (!result.added.empty())
  {
    // a merge changes occupancy and labels, which a journal record does not hold: the whole
    // map goes into a new snapshot generation (compaction), so the merged object is durable too
    const Status c = store_.isOpen() ? store_.compact(*map_) : Status::failure(ErrorCode::kIoError, "store not open");
    if (!c.ok())
    {
      ROS_ERROR("e2map_server: merged object not persisted to '%s': %s", defaultSaveDir().c_str(), c.message.c_str());
      return "not persisted: " + c.message;
    }
    return "";
  }
  JournalRecord rec;
  rec.stamp = ros::WallTime::now().toSec();
  rec.frame = req.robot_pose.header.frame_id;
  rec.x = ev.robot_x;
  rec.y = ev.robot_y;
  rec.score = req.score;
  rec.object = req.object;
  rec.cells = result.cells;
  rec.before = result.before;
  rec.after = result.after;
  const Status r = store_.persist(*map_, rec);
  if (!r.ok())
  {
    ROS_ERROR("e2map_server: update not persisted to '%s': %s", defaultSaveDir().c_str(), r.message.c_str());
    return "not persisted: " + r.message;
  }
  if (config_.compact_every > 0 && store_.journalRecords() >= static_cast<std::size_t>(config_.compact_every))
  {
    const Status c = store_.compact(*map_);  // the event is durable in the old journal either way
    if (!c.ok())
    {
      ROS_WARN("e2map_server: compaction of '%s' failed: %s", store_.dir().c_str(), c.message.c_str());
    }
  }
  return "";
}

}  // namespace e2map
