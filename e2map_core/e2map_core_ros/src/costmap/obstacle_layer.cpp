#include "e2map_core_ros/costmap/obstacle_layer.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <geometry_msgs/TransformStamped.h>
#include <pluginlib/class_list_macros.hpp>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <tf2/LinearMath/Transform.h>
#include <tf2/exceptions.h>
#include <tf2_ros/buffer.h>

#include "e2map_core/costmap/footprint.hpp"
#include "e2map_core/costmap/layered_costmap.hpp"

PLUGINLIB_EXPORT_CLASS(e2map::costmap::ObstacleLayer, e2map::costmap::Layer)

namespace e2map
{
namespace costmap
{
namespace
{
tf2::Transform toTf(const geometry_msgs::TransformStamped& t)
{
  const auto& r = t.transform.rotation;
  const auto& p = t.transform.translation;
  return tf2::Transform(tf2::Quaternion(r.x, r.y, r.z, r.w), tf2::Vector3(p.x, p.y, p.z));
}

Point3 toPoint(const tf2::Vector3& v)
{
  Point3 p;
  p.x = v.x();
  p.y = v.y();
  p.z = v.z();
  return p;
}
}  // namespace

ObstacleLayer::~ObstacleLayer()
{
  dsrv_.reset();
  for (auto& s : sources_)
  {
    s->sub.shutdown();
  }
}

void ObstacleLayer::onInitialize()
{
  ros::NodeHandle nh(ns());
  global_frame_ = layered_costmap_->globalFrame();
  nh.param("transform_tolerance", transform_tolerance_, 0.3);
  nh.param("track_unknown_space", track_unknown_space_, layered_costmap_->trackUnknown());
  nh.param("footprint_clearing_enabled", footprint_clearing_enabled_, true);
  int combination = 1;
  nh.param("combination_method", combination, 1);
  std::string error;
  if (!combinationFromParameter(combination, combination_method_, error))
  {
    throw std::invalid_argument("obstacle layer " + name() + ": " + error);
  }
  dsrv_ = std::make_unique<dynamic_reconfigure::Server<e2map_core_ros::ObstacleLayerConfig>>(nh);
  dsrv_->setCallback([this](e2map_core_ros::ObstacleLayerConfig& c, uint32_t level) { reconfigure(c, level); });
  readSources(nh);
  current_ = true;
}

void ObstacleLayer::readSources(ros::NodeHandle& nh)
{
  double obstacle_range = 2.5;
  double raytrace_range = 3.0;
  double min_h = 0.0;
  double max_h = 2.0;
  nh.param("obstacle_range", obstacle_range, 2.5);
  nh.param("raytrace_range", raytrace_range, 3.0);
  nh.param("min_obstacle_height", min_h, 0.0);
  nh.param("max_obstacle_height", max_h, 2.0);
  std::string names;
  nh.param<std::string>("observation_sources", names, "");
  if (tf_ == nullptr && !names.empty())
  {
    ROS_ERROR_STREAM("obstacle layer " << name() << ": no tf buffer, the observation sources are not subscribed");
    names.clear();
  }
  ros::NodeHandle gnh;  // relative topic names resolve in the node's namespace
  std::istringstream stream(names);
  std::string source_name;
  while (stream >> source_name)
  {
    ros::NodeHandle snh(nh, source_name);
    auto s = std::make_unique<Source>();
    s->name = source_name;
    snh.param<std::string>("topic", s->topic, source_name);
    snh.param<std::string>("data_type", s->data_type, "LaserScan");
    snh.param<std::string>("sensor_frame", s->sensor_frame, "");
    snh.param("marking", s->settings.marking, true);
    snh.param("clearing", s->settings.clearing, true);
    snh.param("inf_is_valid", s->inf_is_valid, false);
    snh.param("obstacle_range", s->settings.obstacle_range, obstacle_range);
    snh.param("raytrace_range", s->settings.raytrace_range, raytrace_range);
    snh.param("min_obstacle_height", s->settings.min_obstacle_height, min_h);
    snh.param("max_obstacle_height", s->settings.max_obstacle_height, max_h);
    snh.param("expected_update_rate", s->expected_update_rate, 0.0);
    snh.param("observation_persistence", s->observation_persistence, 0.0);
    const std::size_t index = sources_.size();
    if (s->data_type == "LaserScan")
    {
      s->sub = gnh.subscribe<sensor_msgs::LaserScan>(
          s->topic, 5, [this, index](const sensor_msgs::LaserScan::ConstPtr& msg) { scanCallback(msg, index); });
    }
    else if (s->data_type == "PointCloud2")
    {
      s->sub = gnh.subscribe<sensor_msgs::PointCloud2>(
          s->topic, 5, [this, index](const sensor_msgs::PointCloud2::ConstPtr& msg) { cloudCallback(msg, index); });
    }
    else
    {
      ROS_ERROR_STREAM("obstacle layer " << name() << ": source '" << source_name << "' has data_type '" << s->data_type
                                         << "' (LaserScan or PointCloud2 expected); skipped");
      continue;
    }
    s->last_update = ros::Time::now();
    ROS_INFO_STREAM("obstacle layer " << name() << ": source '" << source_name << "' (" << s->data_type << " on "
                                      << gnh.resolveName(s->topic) << ", kept " << s->observation_persistence << " s)");
    sources_.push_back(std::move(s));
  }
}

void ObstacleLayer::reconfigure(e2map_core_ros::ObstacleLayerConfig& config, uint32_t /*level*/)
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    CombinationMethod method = combination_method_;
    std::string error;
    if (!combinationFromParameter(config.combination_method, method, error))
    {
      ROS_ERROR_STREAM("obstacle layer " << name() << ": " << error << "; kept the previous one");
    }
    else if (method != combination_method_)
    {
      combination_method_ = method;
      redraw_ = true;
    }
    if (config.footprint_clearing_enabled != footprint_clearing_enabled_)
    {
      footprint_clearing_enabled_ = config.footprint_clearing_enabled;
    }
  }
  setEnabled(config.enabled);
}

void ObstacleLayer::scanCallback(const sensor_msgs::LaserScan::ConstPtr& msg, std::size_t index)
{
  const Source& s = *sources_[index];
  const std::string frame = s.sensor_frame.empty() ? msg->header.frame_id : s.sensor_frame;
  geometry_msgs::TransformStamped t;
  try
  {
    t = tf_->lookupTransform(global_frame_, frame, msg->header.stamp, ros::Duration(transform_tolerance_));
  }
  catch (const tf2::TransformException& e)
  {
    ROS_WARN_STREAM_THROTTLE(5.0, "obstacle layer " << name() << ": scan from '" << frame << "' dropped: " << e.what());
    return;
  }
  const tf2::Transform tr = toTf(t);
  Observation o = s.settings;
  o.origin = toPoint(tr * tf2::Vector3(0.0, 0.0, 0.0));
  for (std::size_t i = 0; i < msg->ranges.size(); ++i)
  {
    const double a = msg->angle_min + static_cast<double>(i) * msg->angle_increment;
    double r = msg->ranges[i];
    bool free_ray = false;
    if (std::isnan(r))
    {
      continue;
    }
    if (std::isinf(r) || r >= msg->range_max)
    {
      if (!s.inf_is_valid || r < 0.0)
      {
        continue;
      }
      r = s.settings.raytrace_range;  // nothing hit: clear the whole ray
      free_ray = true;
    }
    else if (r < msg->range_min)
    {
      continue;
    }
    const Point3 p = toPoint(tr * tf2::Vector3(r * std::cos(a), r * std::sin(a), 0.0));
    (free_ray ? o.free_rays : o.points).push_back(p);
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    sources_[index]->last_update = ros::Time::now();
    keep(index, msg->header.stamp, std::move(o));
  }
}

void ObstacleLayer::cloudCallback(const sensor_msgs::PointCloud2::ConstPtr& msg, std::size_t index)
{
  const Source& s = *sources_[index];
  const std::string frame = s.sensor_frame.empty() ? msg->header.frame_id : s.sensor_frame;
  geometry_msgs::TransformStamped t_cloud;
  geometry_msgs::TransformStamped t_sensor;
  try
  {
    t_cloud = tf_->lookupTransform(global_frame_, msg->header.frame_id, msg->header.stamp,
                                   ros::Duration(transform_tolerance_));
    t_sensor = frame == msg->header.frame_id ?
                   t_cloud :
                   tf_->lookupTransform(global_frame_, frame, msg->header.stamp, ros::Duration(transform_tolerance_));
  }
  catch (const tf2::TransformException& e)
  {
    ROS_WARN_STREAM_THROTTLE(5.0,
                             "obstacle layer " << name() << ": cloud from '" << frame << "' dropped: " << e.what());
    return;
  }
  bool has_xyz = false;
  for (const auto& f : msg->fields)
  {
    has_xyz = has_xyz || f.name == "x";
  }
  if (!has_xyz || msg->point_step == 0)
  {
    ROS_WARN_STREAM_THROTTLE(5.0, "obstacle layer " << name() << ": cloud without x, y, z fields dropped");
    return;
  }
  const tf2::Transform tr = toTf(t_cloud);
  Observation o = s.settings;
  o.origin = toPoint(toTf(t_sensor) * tf2::Vector3(0.0, 0.0, 0.0));
  try
  {
    sensor_msgs::PointCloud2ConstIterator<float> ix(*msg, "x");
    sensor_msgs::PointCloud2ConstIterator<float> iy(*msg, "y");
    sensor_msgs::PointCloud2ConstIterator<float> iz(*msg, "z");
    for (; ix != ix.end(); ++ix, ++iy, ++iz)
    {
      if (!std::isfinite(*ix) || !std::isfinite(*iy) || !std::isfinite(*iz))
      {
        continue;
      }
      const Point3 p = toPoint(tr * tf2::Vector3(*ix, *iy, *iz));
      // points outside the height band neither mark nor clear (as costmap_2d's buffers)
      if (p.z < s.settings.min_obstacle_height || p.z > s.settings.max_obstacle_height)
      {
        continue;
      }
      o.points.push_back(p);
    }
  }
  catch (const std::exception& e)
  {
    ROS_WARN_STREAM_THROTTLE(5.0, "obstacle layer " << name() << ": malformed cloud dropped: " << e.what());
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    sources_[index]->last_update = ros::Time::now();
    keep(index, msg->header.stamp, std::move(o));
  }
}

void ObstacleLayer::addObservation(const Observation& observation)
{
  std::lock_guard<std::mutex> lock(mutex_);
  queue(observation);
}

void ObstacleLayer::addStaticObservation(const Observation& observation)
{
  std::lock_guard<std::mutex> lock(mutex_);
  static_observations_.push_back(observation);
}

void ObstacleLayer::queue(Observation observation)
{
  // a disabled layer is not updated: drop its data instead of piling it up
  if (!isEnabled())
  {
    return;
  }
  pending_.push_back(std::move(observation));
  while (pending_.size() > kMaxPending)
  {
    pending_.pop_front();
  }
}

void ObstacleLayer::keep(std::size_t source, const ros::Time& stamp, Observation observation)
{
  if (!isEnabled())
  {
    return;
  }
  Source& s = *sources_[source];
  s.kept.push_back(Kept{stamp.isZero() ? ros::Time::now() : stamp, std::move(observation)});
  while (s.kept.size() > kMaxPending)
  {
    s.kept.pop_front();
  }
}

void ObstacleLayer::purgeStale()
{
  // as costmap_2d's observation buffers: persistence 0 keeps the newest observation only, else
  // the ones not older than the persistence (by their stamps, against the newest)
  for (auto& s : sources_)
  {
    if (s->observation_persistence <= 0.0)
    {
      while (s->kept.size() > 1)
      {
        s->kept.pop_front();
      }
      continue;
    }
    while (!s->kept.empty() && (ros::Time::now() - s->kept.front().stamp).toSec() > s->observation_persistence)
    {
      s->kept.pop_front();
    }
  }
}

void ObstacleLayer::updateBounds(double robot_x, double robot_y, double robot_yaw, Bounds& bounds)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (redraw_)
  {
    touchWindow(grid_.fullWindow(), bounds);
    redraw_ = false;
  }
  purgeStale();
  std::vector<const Observation*> all;
  for (const Observation& o : static_observations_)
  {
    all.push_back(&o);
  }
  for (const auto& s : sources_)
  {
    for (const Kept& k : s->kept)
    {
      all.push_back(&k.observation);
    }
  }
  for (const Observation& o : pending_)
  {
    all.push_back(&o);
  }
  applyToGrid(all, bounds);
  pending_.clear();
  if (footprint_clearing_enabled_)
  {
    clearFootprint(robot_x, robot_y, robot_yaw, bounds);
  }
}

void ObstacleLayer::applyToGrid(const std::vector<const Observation*>& observations, Bounds& bounds)
{
  applyObservations(grid_, observations, bounds);
}

void ObstacleLayer::clearFootprint(double robot_x, double robot_y, double robot_yaw, Bounds& bounds)
{
  const std::vector<FootprintPoint> polygon =
      transformFootprint(robot_x, robot_y, robot_yaw, layered_costmap_->footprint());
  for (const FootprintPoint& p : polygon)
  {
    int ix = 0;
    int iy = 0;
    if (!grid_.worldToMap(p.x, p.y, ix, iy))
    {
      return;  // costmap_2d's setConvexPolygonCost: nothing unless every corner is on the grid
    }
  }
  for (const auto& cell : polygonCells(grid_, polygon))
  {
    if (grid_.cost(cell.first, cell.second) != kFreeSpace)
    {
      grid_.setCost(cell.first, cell.second, kFreeSpace);
      touchCell(cell.first, cell.second, bounds);
    }
  }
}

void ObstacleLayer::updateCosts(Costmap2D& master, const CellWindow& window)
{
  std::lock_guard<std::mutex> lock(mutex_);
  combine(master, window, combination_method_, !track_unknown_space_);
}

void ObstacleLayer::reset()
{
  std::lock_guard<std::mutex> lock(mutex_);
  grid_.resetMap();
  pending_.clear();
  static_observations_.clear();
  for (auto& s : sources_)
  {
    s->kept.clear();
  }
  redraw_ = true;
}

void ObstacleLayer::onOriginChanged()
{
  std::lock_guard<std::mutex> lock(mutex_);
  GridLayer::onOriginChanged();
}

bool ObstacleLayer::isCurrent() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  const ros::Time now = ros::Time::now();
  for (const auto& s : sources_)
  {
    if (s->expected_update_rate > 0.0 && (now - s->last_update).toSec() > 1.0 / s->expected_update_rate)
    {
      return false;
    }
  }
  return true;
}

void ObstacleLayer::matchSize()
{
  std::lock_guard<std::mutex> lock(mutex_);
  grid_.setDefaultValue(kNoInformation);
  GridLayer::matchSize();
  redraw_ = true;
}

}  // namespace costmap
}  // namespace e2map
