#include "e2map_core_ros/costmap/layered_costmap_ros.hpp"

#include <cmath>
#include <stdexcept>

#include <geometry_msgs/PolygonStamped.h>
#include <map_msgs/OccupancyGridUpdate.h>

#include <geometry_msgs/TransformStamped.h>
#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2/exceptions.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include "e2map_core_ros/costmap/footprint_params.hpp"

namespace e2map
{
namespace costmap
{
LayeredCostmapROS::LayeredCostmapROS(const ros::NodeHandle& nh, tf2_ros::Buffer* tf)
  : nh_(nh), ns_(nh.getNamespace()), tf_(tf)
{
  std::string global_frame;
  bool track_unknown = false;
  bool rolling_window = false;
  nh_.param<std::string>("global_frame", global_frame, "map");
  nh_.param<std::string>("robot_base_frame", robot_base_frame_, "base_link");
  nh_.param("transform_tolerance", transform_tolerance_, 0.3);
  nh_.param("track_unknown_space", track_unknown, false);
  nh_.param("rolling_window", rolling_window, false);
  nh_.param("publish_costmap", publish_costmap_, true);
  nh_.param("update_frequency", update_frequency_, 5.0);
  nh_.param("publish_frequency", publish_frequency_, 0.0);
  if (!std::isfinite(update_frequency_) || update_frequency_ < 0.0 || !std::isfinite(publish_frequency_) ||
      publish_frequency_ < 0.0)
  {
    throw std::invalid_argument(ns_ + ": update_frequency and publish_frequency must be finite and >= 0 Hz");
  }
  layered_ = std::make_unique<LayeredCostmap>(global_frame, track_unknown);
  layered_->setRollingWindow(rolling_window);
  loadGeometry();
  loadFootprint();
  if (publish_costmap_)
  {
    costmap_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("costmap", 1, true);
    updates_pub_ = nh_.advertise<map_msgs::OccupancyGridUpdate>("costmap_updates", 10);
  }
  std::string footprint_topic;
  std::string published_footprint_topic;
  nh_.param<std::string>("footprint_topic", footprint_topic, "footprint");
  nh_.param<std::string>("published_footprint_topic", published_footprint_topic, "oriented_footprint");
  footprint_pub_ = nh_.advertise<geometry_msgs::PolygonStamped>(published_footprint_topic, 1);
  footprint_sub_ = nh_.subscribe<geometry_msgs::Polygon>(
      footprint_topic, 1, [this](const geometry_msgs::Polygon::ConstPtr& msg) { footprintCallback(msg); });
  loadPlugins();
  advertiseServices();
}

LayeredCostmapROS::~LayeredCostmapROS()
{
  stopUpdateThread();
  services_.clear();
  footprint_sub_.shutdown();
  // the layers must go before the class loader that made them
  layered_.reset();
  loader_.reset();
}

void LayeredCostmapROS::loadGeometry()
{
  // costmap_2d's width / height are metres (a map without a static layer, or the rolling window)
  double width = 0.0;
  double height = 0.0;
  double resolution = 0.05;
  double origin_x = 0.0;
  double origin_y = 0.0;
  nh_.param("width", width, 0.0);
  nh_.param("height", height, 0.0);
  nh_.param("resolution", resolution, 0.05);
  nh_.param("origin_x", origin_x, 0.0);
  nh_.param("origin_y", origin_y, 0.0);
  if (!(width > 0.0 && height > 0.0))
  {
    if (layered_->rollingWindow())
    {
      throw std::invalid_argument(ns_ + ": a rolling_window costmap needs width and height > 0 (m)");
    }
    return;
  }
  if (!std::isfinite(resolution) || resolution <= 0.0 || !std::isfinite(width) || !std::isfinite(height))
  {
    errors_.push_back("resolution must be > 0 (got " + std::to_string(resolution) + "), map size not set");
    ROS_ERROR_STREAM("costmap " << ns_ << ": " << errors_.back());
    return;
  }
  // costmap_2d: cells = width / resolution, truncated (with a tolerance for 3.0 / 0.05 = 59.999...)
  const int cells_x = static_cast<int>(width / resolution + 1e-6);
  const int cells_y = static_cast<int>(height / resolution + 1e-6);
  layered_->resizeMap(cells_x, cells_y, resolution, origin_x, origin_y);
}

void LayeredCostmapROS::loadFootprint()
{
  FootprintParams params;
  std::string error;
  if (!loadFootprintParams(nh_, 0.18, params, error))
  {
    throw std::invalid_argument("costmap " + ns_ + ": bad footprint: " + error);
  }
  unpadded_footprint_ = params.unpadded;
  footprint_padding_ = params.padding;
  layered_->setFootprint(params.padded);
}

void LayeredCostmapROS::loadPlugins()
{
  XmlRpc::XmlRpcValue plugins;
  if (!nh_.getParam("plugins", plugins))
  {
    ROS_WARN_STREAM("costmap " << ns_ << ": no 'plugins' list, the costmap has no layers");
    return;
  }
  if (plugins.getType() != XmlRpc::XmlRpcValue::TypeArray)
  {
    errors_.push_back("'plugins' must be a list of {name, type}");
    ROS_ERROR_STREAM("costmap " << ns_ << ": " << errors_.back());
    return;
  }
  loader_ = std::make_unique<pluginlib::ClassLoader<Layer>>("e2map_core", "e2map::costmap::Layer");
  for (int i = 0; i < plugins.size(); ++i)
  {
    XmlRpc::XmlRpcValue& entry = plugins[i];
    if (entry.getType() != XmlRpc::XmlRpcValue::TypeStruct || !entry.hasMember("name") || !entry.hasMember("type") ||
        entry["name"].getType() != XmlRpc::XmlRpcValue::TypeString ||
        entry["type"].getType() != XmlRpc::XmlRpcValue::TypeString)
    {
      errors_.push_back("plugins[" + std::to_string(i) + "] must be {name: <string>, type: <string>}");
      ROS_ERROR_STREAM("costmap " << ns_ << ": " << errors_.back());
      continue;
    }
    const std::string name = static_cast<std::string>(entry["name"]);
    const std::string type = static_cast<std::string>(entry["type"]);
    std::shared_ptr<Layer> layer;
    try
    {
      // createUniqueInstance exists in both pluginlib generations (Noetic and Debian's)
      layer = std::shared_ptr<Layer>(loader_->createUniqueInstance(type));
    }
    catch (const pluginlib::PluginlibException& e)
    {
      errors_.push_back("cannot load layer '" + name + "' of type '" + type + "': " + e.what());
      ROS_ERROR_STREAM("costmap " << ns_ << ": " << errors_.back());
      continue;
    }
    layered_->addLayer(layer);
    layer->initialize(layered_.get(), name, ros::names::append(ns_, name), tf_);
    ROS_INFO_STREAM("costmap " << ns_ << ": loaded layer '" << name << "' (" << type << ")");
  }
}

UpdateReport LayeredCostmapROS::updateMap(double robot_x, double robot_y, double robot_yaw)
{
  std::lock_guard<std::recursive_mutex> lock(layered_->mutex());
  const UpdateReport report = layered_->updateMap(robot_x, robot_y, robot_yaw);
  if (!report.window.empty() || report.resized)
  {
    unpublished_ = true;
    publish_full_ = publish_full_ || report.resized;
    publish_window_.merge(report.window);
  }
  publishFootprint(robot_x, robot_y, robot_yaw);
  return report;
}

bool LayeredCostmapROS::updateMap(UpdateReport& report, std::string& error)
{
  double x;
  double y;
  double yaw;
  if (!getRobotPose(x, y, yaw, error))
  {
    return false;
  }
  report = updateMap(x, y, yaw);
  return true;
}

bool LayeredCostmapROS::getRobotPose(double& x, double& y, double& yaw, std::string& error) const
{
  if (tf_ == nullptr)
  {
    error = "no tf buffer given to the costmap";
    return false;
  }
  geometry_msgs::TransformStamped t;
  try
  {
    t = tf_->lookupTransform(globalFrame(), robot_base_frame_, ros::Time(0));
  }
  catch (const tf2::TransformException& e)
  {
    error = "no transform " + globalFrame() + " <- " + robot_base_frame_ + ": " + e.what();
    return false;
  }
  const ros::Time now = ros::Time::now();
  if (transform_tolerance_ > 0.0 && !t.header.stamp.isZero() && (now - t.header.stamp).toSec() > transform_tolerance_)
  {
    error = "transform " + globalFrame() + " <- " + robot_base_frame_ + " is " +
            std::to_string((now - t.header.stamp).toSec()) + " s old (tolerance " +
            std::to_string(transform_tolerance_) + " s)";
    return false;
  }
  x = t.transform.translation.x;
  y = t.transform.translation.y;
  tf2::Quaternion q(t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z, t.transform.rotation.w);
  double roll;
  double pitch;
  tf2::Matrix3x3(q).getRPY(roll, pitch, yaw);
  return true;
}

std::int8_t LayeredCostmapROS::costToOccupancy(std::uint8_t cost)
{
  if (cost == kNoInformation)
  {
    return -1;
  }
  if (cost == kLethalObstacle)
  {
    return 100;
  }
  if (cost == kInscribedInflatedObstacle)
  {
    return 99;
  }
  if (cost == kFreeSpace)
  {
    return 0;
  }
  // 1..252 -> 1..98
  return static_cast<std::int8_t>(1 + (static_cast<int>(cost) - 1) * 97 / 251);
}

void LayeredCostmapROS::toOccupancyGrid(nav_msgs::OccupancyGrid& msg) const
{
  std::lock_guard<std::recursive_mutex> lock(layered_->mutex());
  const Costmap2D& m = layered_->costmap();
  msg.header.frame_id = globalFrame();
  msg.header.stamp = ros::Time::now();
  msg.info.map_load_time = msg.header.stamp;
  msg.info.resolution = static_cast<float>(m.resolution());
  msg.info.width = static_cast<std::uint32_t>(m.sizeX());
  msg.info.height = static_cast<std::uint32_t>(m.sizeY());
  msg.info.origin.position.x = m.originX();
  msg.info.origin.position.y = m.originY();
  msg.info.origin.orientation.w = 1.0;
  msg.data.resize(m.cells().size());
  for (std::size_t i = 0; i < m.cells().size(); ++i)
  {
    msg.data[i] = costToOccupancy(m.cells()[i]);
  }
}

void LayeredCostmapROS::publish()
{
  // published on every change even without subscribers, so that the latched message a new
  // subscriber receives is never stale
  std::lock_guard<std::recursive_mutex> lock(layered_->mutex());
  if (!publish_costmap_ || !unpublished_ || !layered_->isSizeSet())
  {
    return;
  }
  const ros::WallTime now = ros::WallTime::now();
  if (publish_frequency_ > 0.0 && !last_publish_.isZero() && (now - last_publish_).toSec() < 1.0 / publish_frequency_)
  {
    return;  // the changes accumulate until the next publication
  }
  last_publish_ = now;
  unpublished_ = false;
  nav_msgs::OccupancyGrid msg;
  toOccupancyGrid(msg);
  if (!publish_full_ && !publish_window_.empty())
  {
    // costmap_2d's costmap_updates: the changed window, in the grid published before
    const CellWindow w = layered_->costmap().clip(publish_window_);
    map_msgs::OccupancyGridUpdate update;
    update.header = msg.header;
    update.x = w.min_x;
    update.y = w.min_y;
    update.width = static_cast<std::uint32_t>(w.width());
    update.height = static_cast<std::uint32_t>(w.height());
    update.data.reserve(w.area());
    for (int iy = w.min_y; iy < w.max_y; ++iy)
    {
      for (int ix = w.min_x; ix < w.max_x; ++ix)
      {
        update.data.push_back(msg.data[layered_->costmap().index(ix, iy)]);
      }
    }
    updates_pub_.publish(update);
  }
  publish_full_ = false;
  publish_window_ = CellWindow{};
  costmap_pub_.publish(msg);
}

}  // namespace costmap
}  // namespace e2map
