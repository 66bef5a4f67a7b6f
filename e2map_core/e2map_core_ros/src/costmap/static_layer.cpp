#include "e2map_core_ros/costmap/static_layer.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

#include <pluginlib/class_list_macros.hpp>

#include "e2map_core/map_io.hpp"

#include "e2map_core/costmap/cost_conversion.hpp"
#include "e2map_core/costmap/layered_costmap.hpp"

PLUGINLIB_EXPORT_CLASS(e2map::costmap::StaticLayer, e2map::costmap::Layer)

namespace e2map
{
namespace costmap
{
namespace
{
/// A map_server YAML file through e2map::loadMapServerYaml with map_server's own values, the
/// image read by the core library's one reader (readMapImage: OpenCV, PGM, PNG, ...). False
/// with a message, `out` untouched, on any problem.
bool loadMapServerFile(const std::string& yaml_path, OccupancyData& out, std::string& error)
{
  OccupancyMap map;
  const Status r = loadMapServerYaml(yaml_path, map, MapServerValues::kOccupancyGrid);
  if (!r.ok())
  {
    error = r.message;
    return false;
  }
  out.width = map.geometry.width();
  out.height = map.geometry.height();
  out.resolution = map.geometry.resolution();
  out.origin_x = map.geometry.originX();
  out.origin_y = map.geometry.originY();
  out.origin_yaw = 0.0;  // loadMapServerYaml refuses other yaws
  out.data = std::move(map.occupancy);
  return true;
}
}  // namespace

StaticLayer::~StaticLayer()
{
  dsrv_.reset();
}

void StaticLayer::onInitialize()
{
  ros::NodeHandle nh(ns());
  global_frame_ = layered_costmap_->globalFrame();
  track_unknown_ = layered_costmap_->trackUnknown();
  nh.param("track_unknown_space", track_unknown_, track_unknown_);
  nh.param("first_map_only", first_map_only_, false);
  std::string map_file;
  std::string map_topic;
  nh.param<std::string>("map_file", map_file, "");
  nh.param<std::string>("map_topic", map_topic, "map");

  dsrv_ = std::make_unique<dynamic_reconfigure::Server<e2map_core_ros::StaticLayerConfig>>(nh);
  dsrv_->setCallback([this](e2map_core_ros::StaticLayerConfig& c, uint32_t level) { reconfigure(c, level); });

  if (!map_file.empty())
  {
    OccupancyData map;
    std::string error;
    if (!loadMapServerFile(map_file, map, error) || !setMap(map, error))
    {
      ROS_ERROR_STREAM("static layer " << name() << ": " << error);
    }
    else
    {
      // give the master its geometry right away (users can query it before the first update)
      layered_costmap_->resizeMap(map.width, map.height, map.resolution, map.origin_x, map.origin_y);
      ROS_INFO_STREAM("static layer " << name() << ": loaded " << map_file << " (" << map.width << " x " << map.height
                                      << " cells, " << map.resolution << " m)");
    }
  }
  else
  {
    // relative topic names resolve in the node's namespace (as costmap_2d's static layer)
    ros::NodeHandle gnh;
    map_sub_ = gnh.subscribe<nav_msgs::OccupancyGrid>(
        map_topic, 1, [this](const nav_msgs::OccupancyGrid::ConstPtr& msg) { mapCallback(msg); });
  }
}

void StaticLayer::reconfigure(e2map_core_ros::StaticLayerConfig& config, uint32_t /*level*/)
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (config.trinary_costmap != trinary_ || config.lethal_cost_threshold != lethal_threshold_)
    {
      trinary_ = config.trinary_costmap;
      lethal_threshold_ = config.lethal_cost_threshold;
      redraw_ = true;
    }
  }
  setEnabled(config.enabled);
}

void StaticLayer::mapCallback(const nav_msgs::OccupancyGrid::ConstPtr& msg)
{
  if (first_map_only_)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (have_map_)
    {
      return;
    }
  }
  if (!msg->header.frame_id.empty() && msg->header.frame_id != global_frame_)
  {
    ROS_ERROR_STREAM_THROTTLE(5.0, "static layer " << name() << ": map in frame '" << msg->header.frame_id
                                                   << "', costmap in '" << global_frame_ << "'; map ignored");
    return;
  }
  OccupancyData map;
  map.width = static_cast<int>(msg->info.width);
  map.height = static_cast<int>(msg->info.height);
  map.resolution = msg->info.resolution;
  map.origin_x = msg->info.origin.position.x;
  map.origin_y = msg->info.origin.position.y;
  const auto& q = msg->info.origin.orientation;
  map.origin_yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
  map.data = msg->data;
  std::string error;
  if (!setMap(map, error))
  {
    ROS_ERROR_STREAM_THROTTLE(5.0, "static layer " << name() << ": " << error);
  }
}

bool StaticLayer::setMap(const OccupancyData& map, std::string& error)
{
  if (map.width <= 0 || map.height <= 0 ||
      map.data.size() != static_cast<std::size_t>(map.width) * static_cast<std::size_t>(map.height))
  {
    error = "map has " + std::to_string(map.data.size()) + " cells for " + std::to_string(map.width) + " x " +
            std::to_string(map.height) + "; ignored";
    return false;
  }
  if (!std::isfinite(map.resolution) || map.resolution <= 0.0 || !std::isfinite(map.origin_x) ||
      !std::isfinite(map.origin_y))
  {
    error = "map resolution must be > 0 and its origin finite; ignored";
    return false;
  }
  if (std::abs(map.origin_yaw) > 1e-6)
  {
    error = "rotated map origins (yaw != 0) are not supported; ignored";
    return false;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  map_ = map;
  have_map_ = true;
  map_pending_ = true;
  return true;
}

void StaticLayer::fillGrid()
{
  // own grid has the master's geometry; the map is sampled at the master cell centres
  const bool same = grid_.sizeX() == map_.width && grid_.sizeY() == map_.height &&
                    std::abs(grid_.resolution() - map_.resolution) < 1e-9 &&
                    std::abs(grid_.originX() - map_.origin_x) < 1e-9 &&
                    std::abs(grid_.originY() - map_.origin_y) < 1e-9;
  const std::uint8_t outside = track_unknown_ ? kNoInformation : kFreeSpace;
  for (int iy = 0; iy < grid_.sizeY(); ++iy)
  {
    for (int ix = 0; ix < grid_.sizeX(); ++ix)
    {
      int mx = ix;
      int my = iy;
      if (!same)
      {
        double wx;
        double wy;
        grid_.mapToWorld(ix, iy, wx, wy);
        mx = static_cast<int>(std::floor((wx - map_.origin_x) / map_.resolution));
        my = static_cast<int>(std::floor((wy - map_.origin_y) / map_.resolution));
      }
      std::uint8_t v = outside;
      if (mx >= 0 && my >= 0 && mx < map_.width && my < map_.height)
      {
        v = occupancyToCost(map_.data[static_cast<std::size_t>(my) * static_cast<std::size_t>(map_.width) +
                                      static_cast<std::size_t>(mx)],
                            track_unknown_, trinary_, lethal_threshold_);
      }
      grid_.setCost(ix, iy, v);
    }
  }
}

void StaticLayer::updateBounds(double /*robot_x*/, double /*robot_y*/, double /*robot_yaw*/, Bounds& bounds)
{
  std::unique_lock<std::mutex> lock(mutex_);
  if (!have_map_ || (!map_pending_ && !redraw_))
  {
    return;
  }
  if (map_pending_)
  {
    const Costmap2D& master = layered_costmap_->costmap();
    const bool same = master.sizeX() == map_.width && master.sizeY() == map_.height &&
                      std::abs(master.resolution() - map_.resolution) < 1e-9 &&
                      std::abs(master.originX() - map_.origin_x) < 1e-9 &&
                      std::abs(master.originY() - map_.origin_y) < 1e-9;
    if (!same)
    {
      const OccupancyData map = map_;
      lock.unlock();  // resizeMap calls matchSize() on every layer, this one included
      layered_costmap_->resizeMap(map.width, map.height, map.resolution, map.origin_x, map.origin_y);
      lock.lock();
    }
  }
  fillGrid();
  map_pending_ = false;
  redraw_ = false;
  current_ = true;
  touchWindow(grid_.fullWindow(), bounds);
}

void StaticLayer::updateCosts(Costmap2D& master, const CellWindow& window)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (!have_map_)
  {
    return;
  }
  combine(master, window, CombinationMethod::kTrueOverwrite);
}

void StaticLayer::matchSize()
{
  std::lock_guard<std::mutex> lock(mutex_);
  GridLayer::matchSize();
  if (have_map_)
  {
    fillGrid();
  }
}

void StaticLayer::reset()
{
  std::lock_guard<std::mutex> lock(mutex_);
  redraw_ = true;
}

}  // namespace costmap
}  // namespace e2map
