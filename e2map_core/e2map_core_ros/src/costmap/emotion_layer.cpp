#include "e2map_core_ros/costmap/emotion_layer.hpp"

#include <algorithm>
#include <cmath>

#include <pluginlib/class_list_macros.hpp>

#include "e2map_core/costmap/cost_conversion.hpp"
#include "e2map_core/costmap/layered_costmap.hpp"

PLUGINLIB_EXPORT_CLASS(e2map::costmap::EmotionLayer, e2map::costmap::Layer)

namespace e2map
{
namespace costmap
{
EmotionLayer::~EmotionLayer()
{
  dsrv_.reset();
}

void EmotionLayer::onInitialize()
{
  ros::NodeHandle nh(ns());
  global_frame_ = layered_costmap_->globalFrame();
  std::string map_topic;
  std::string update_topic;
  nh.param<std::string>("map_topic", map_topic, "/e2map_server/cost_map");
  nh.param<std::string>("update_topic", update_topic, map_topic + "_updates");

  dsrv_ = std::make_unique<dynamic_reconfigure::Server<e2map_core_ros::EmotionLayerConfig>>(nh);
  dsrv_->setCallback([this](e2map_core_ros::EmotionLayerConfig& c, uint32_t level) { reconfigure(c, level); });

  // relative topic names resolve in the node's namespace
  ros::NodeHandle gnh;
  map_sub_ = gnh.subscribe<nav_msgs::OccupancyGrid>(map_topic, 1, [this](const nav_msgs::OccupancyGrid::ConstPtr& msg) {
    std::string error;
    if (!setCostMap(*msg, error))
    {
      ROS_ERROR_STREAM_THROTTLE(5.0, "emotion layer " << name() << ": " << error);
      return;
    }
    layered_costmap_->notifyNewData(*this);  // the navigation node updates its costmap at once
  });
  update_sub_ = gnh.subscribe<map_msgs::OccupancyGridUpdate>(
      update_topic, 50, [this](const map_msgs::OccupancyGridUpdate::ConstPtr& msg) {
        std::string error;
        if (!applyUpdate(*msg, error))
        {
          ROS_ERROR_STREAM_THROTTLE(5.0, "emotion layer " << name() << ": " << error);
          return;
        }
        layered_costmap_->notifyNewData(*this);
      });
}

void EmotionLayer::reconfigure(e2map_core_ros::EmotionLayerConfig& config, uint32_t /*level*/)
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const bool changed = std::abs(config.weight - weight_) > 0.0 || config.track_unknown != track_unknown_;
    weight_ = config.weight;
    track_unknown_ = config.track_unknown;
    if (changed && have_map_)
    {
      project(0, 0, map_geometry_.width(), map_geometry_.height());
    }
  }
  setEnabled(config.enabled);
}

bool EmotionLayer::setCostMap(const nav_msgs::OccupancyGrid& msg, std::string& error)
{
  const int w = static_cast<int>(msg.info.width);
  const int h = static_cast<int>(msg.info.height);
  if (w <= 0 || h <= 0 || msg.data.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h))
  {
    error = "cost map has " + std::to_string(msg.data.size()) + " cells for " + std::to_string(w) + " x " +
            std::to_string(h) + "; ignored";
    return false;
  }
  if (!std::isfinite(msg.info.resolution) || msg.info.resolution <= 0.0f ||
      !std::isfinite(msg.info.origin.position.x) || !std::isfinite(msg.info.origin.position.y))
  {
    error = "cost map resolution must be > 0 and its origin finite; ignored";
    return false;
  }
  if (!msg.header.frame_id.empty() && msg.header.frame_id != global_frame_)
  {
    error = "cost map in frame '" + msg.header.frame_id + "', costmap in '" + global_frame_ + "'; ignored";
    return false;
  }
  const auto& q = msg.info.origin.orientation;
  if (std::abs(q.z) > 1e-6 || std::abs(q.x) > 1e-6 || std::abs(q.y) > 1e-6)
  {
    error = "rotated cost map origins are not supported; ignored";
    return false;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (have_map_)
  {
    dirtyMapExtent();  // the cells the old map covered must be redrawn too (it may have moved or shrunk)
  }
  map_geometry_ = GridGeometry(msg.info.resolution, msg.info.origin.position.x, msg.info.origin.position.y, w, h);
  values_ = msg.data;
  have_map_ = true;
  current_ = true;
  grid_.resetMap();
  project(0, 0, map_geometry_.width(), map_geometry_.height());
  return true;
}

bool EmotionLayer::applyUpdate(const map_msgs::OccupancyGridUpdate& msg, std::string& error)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (!have_map_)
  {
    error = "cost map update before any cost map; ignored";
    return false;
  }
  if (!msg.header.frame_id.empty() && msg.header.frame_id != global_frame_)
  {
    error = "cost map update in frame '" + msg.header.frame_id + "', costmap in '" + global_frame_ + "'; ignored";
    return false;
  }
  const long x0 = msg.x;
  const long y0 = msg.y;
  const long w = msg.width;
  const long h = msg.height;
  const long map_w = map_geometry_.width();
  const long map_h = map_geometry_.height();
  if (x0 < 0 || y0 < 0 || x0 + w > map_w || y0 + h > map_h ||
      msg.data.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h))
  {
    error = "cost map update window (" + std::to_string(x0) + ", " + std::to_string(y0) + ", " + std::to_string(w) +
            " x " + std::to_string(h) + ", " + std::to_string(msg.data.size()) + " values) does not fit the " +
            std::to_string(map_w) + " x " + std::to_string(map_h) + " map; ignored";
    return false;
  }
  for (long iy = 0; iy < h; ++iy)
  {
    std::copy(msg.data.begin() + iy * w, msg.data.begin() + (iy + 1) * w, values_.begin() + (y0 + iy) * map_w + x0);
  }
  project(static_cast<int>(x0), static_cast<int>(y0), static_cast<int>(x0 + w), static_cast<int>(y0 + h));
  return true;
}

void EmotionLayer::project(int x0, int y0, int x1, int y1)
{
  if (x1 <= x0 || y1 <= y0)
  {
    return;
  }
  Bounds box;
  const GridGeometry& g = map_geometry_;
  box.expand(g.originX() + x0 * g.resolution(), g.originY() + y0 * g.resolution());
  box.expand(g.originX() + x1 * g.resolution(), g.originY() + y1 * g.resolution());
  dirty_.expand(box);
  if (grid_.sizeX() == 0 || grid_.sizeY() == 0)
  {
    return;  // projected at matchSize
  }
  const CellWindow win = grid_.boundsToWindow(box);
  const std::uint8_t unknown = kNoInformation;
  for (int iy = win.min_y; iy < win.max_y; ++iy)
  {
    for (int ix = win.min_x; ix < win.max_x; ++ix)
    {
      double wx;
      double wy;
      grid_.mapToWorld(ix, iy, wx, wy);
      int ex = 0;
      int ey = 0;
      std::uint8_t v = unknown;
      if (g.worldToCell(wx, wy, ex, ey))
      {
        v = emotionToCost(values_[g.index(ex, ey)], weight_, kNoInformation);
      }
      grid_.setCost(ix, iy, v);
    }
  }
}

void EmotionLayer::updateBounds(double /*robot_x*/, double /*robot_y*/, double /*robot_yaw*/, Bounds& bounds)
{
  std::unique_lock<std::mutex> lock(mutex_);
  if (have_map_ && !layered_costmap_->isSizeSet())
  {
    // no static layer gave the master a size: take the emotion map's geometry
    const GridGeometry g = map_geometry_;
    lock.unlock();  // resizeMap calls matchSize() on every layer, this one included
    layered_costmap_->resizeMap(g.width(), g.height(), g.resolution(), g.originX(), g.originY());
    lock.lock();
  }
  bounds.expand(dirty_);
  dirty_ = Bounds();
}

void EmotionLayer::updateCosts(Costmap2D& master, const CellWindow& window)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (!have_map_)
  {
    return;
  }
  if (!track_unknown_)
  {
    combine(master, window, CombinationMethod::kMaximum);
    return;
  }
  // unknown cells of the emotion map are written as 255 (the largest value wins)
  if (!grid_.sameGeometry(master))
  {
    return;
  }
  const CellWindow w = master.clip(window);
  for (int iy = w.min_y; iy < w.max_y; ++iy)
  {
    const std::size_t base = master.index(w.min_x, iy);
    for (int k = 0; k < w.width(); ++k)
    {
      std::uint8_t& dst = master.data()[base + static_cast<std::size_t>(k)];
      dst = std::max(dst, grid_.data()[base + static_cast<std::size_t>(k)]);
    }
  }
}

void EmotionLayer::matchSize()
{
  std::lock_guard<std::mutex> lock(mutex_);
  grid_.setDefaultValue(kNoInformation);
  GridLayer::matchSize();
  if (have_map_)
  {
    project(0, 0, map_geometry_.width(), map_geometry_.height());
  }
}

void EmotionLayer::dirtyMapExtent()
{
  const GridGeometry& g = map_geometry_;
  dirty_.expand(g.originX(), g.originY());
  dirty_.expand(g.originX() + g.width() * g.resolution(), g.originY() + g.height() * g.resolution());
}

void EmotionLayer::reset()
{
  // the emotion map is the robot's experience from e2map_server, not sensor data: a reset
  // (clear_costmaps) keeps it and redraws it; e2map_server's reset_emotion forgets it
  std::lock_guard<std::mutex> lock(mutex_);
  if (have_map_)
  {
    dirtyMapExtent();
  }
}

}  // namespace costmap
}  // namespace e2map
