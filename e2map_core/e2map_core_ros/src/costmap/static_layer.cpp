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
  nh.param("use_maximum", use_maximum_, false);
  nh.param("unknown_cost_value", unknown_cost_value_, -1);
  bool subscribe_to_updates = false;
  nh.param("subscribe_to_updates", subscribe_to_updates, false);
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
    else if (!layered_costmap_->rollingWindow())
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
    if (subscribe_to_updates)
    {
      update_sub_ = gnh.subscribe<map_msgs::OccupancyGridUpdate>(
          map_topic + "_updates", 10, [this](const map_msgs::OccupancyGridUpdate::ConstPtr& msg) {
            std::string error;
            if (!applyUpdate(*msg, error))
            {
              ROS_ERROR_STREAM_THROTTLE(5.0, "static layer " << name() << ": " << error);
              return;
            }
            layered_costmap_->notifyNewData(*this);
          });
    }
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
    return;
  }
  layered_costmap_->notifyNewData(*this);  // e.g. e2map_server merged a new object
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

bool StaticLayer::applyUpdate(const map_msgs::OccupancyGridUpdate& update, std::string& error)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const long long x0 = update.x;
  const long long y0 = update.y;
  const long long w = update.width;
  const long long h = update.height;
  if (!have_map_ || x0 + w > map_.width || y0 + h > map_.height ||
      update.data.size() != static_cast<std::size_t>(w * h))
  {
    error = have_map_ ? "update window " + std::to_string(w) + " x " + std::to_string(h) + " at (" +
                            std::to_string(x0) + ", " + std::to_string(y0) + ") does not fit the map; ignored" :
                        "update before any map; ignored";
    return false;
  }
  for (long long iy = 0; iy < h; ++iy)
  {
    for (long long ix = 0; ix < w; ++ix)
    {
      map_.data[static_cast<std::size_t>((y0 + iy) * map_.width + x0 + ix)] =
          update.data[static_cast<std::size_t>(iy * w + ix)];
    }
  }
  update_dirty_.expand(map_.origin_x + x0 * map_.resolution, map_.origin_y + y0 * map_.resolution);
  update_dirty_.expand(map_.origin_x + (x0 + w) * map_.resolution, map_.origin_y + (y0 + h) * map_.resolution);
  return true;
}

bool StaticLayer::sameGeometryAsMap(const Costmap2D& grid) const
{
  return grid.sizeX() == map_.width && grid.sizeY() == map_.height &&
         std::abs(grid.resolution() - map_.resolution) < 1e-9 && std::abs(grid.originX() - map_.origin_x) < 1e-9 &&
         std::abs(grid.originY() - map_.origin_y) < 1e-9;
}

void StaticLayer::fillGrid()
{
  // own grid has the master's geometry; the map is sampled at the master cell centres; cells
  // off the map are unknown (track_unknown_space) or free, as the map's unknown cells
  const bool same = sameGeometryAsMap(grid_);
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
                            track_unknown_, trinary_, lethal_threshold_, unknown_cost_value_);
      }
      grid_.setCost(ix, iy, v);
    }
  }
}

void StaticLayer::updateBounds(double /*robot_x*/, double /*robot_y*/, double /*robot_yaw*/, Bounds& bounds)
{
  std::unique_lock<std::mutex> lock(mutex_);
  if (have_map_ && !map_pending_ && !redraw_ && !update_dirty_.empty())
  {
    fillGrid();  // update windows only: the rest of the grid is unchanged
    bounds.expand(update_dirty_);
    update_dirty_ = Bounds();
    return;
  }
  if (!have_map_ || (!map_pending_ && !redraw_))
  {
    return;
  }
  update_dirty_ = Bounds();
  if (map_pending_ && !layered_costmap_->rollingWindow())
  {
    if (!sameGeometryAsMap(layered_costmap_->costmap()))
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
  combine(master, window, use_maximum_ ? CombinationMethod::kMaximum : CombinationMethod::kTrueOverwrite);
}

void StaticLayer::onOriginChanged()
{
  std::lock_guard<std::mutex> lock(mutex_);
  GridLayer::onOriginChanged();
  if (have_map_)
  {
    fillGrid();
  }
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
