#include "e2map_core_ros/costmap/layered_costmap_ros.hpp"

#include <cmath>

#include <geometry_msgs/TransformStamped.h>
#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2/exceptions.h>
#include <xmlrpcpp/XmlRpcValue.h>

namespace e2map
{
namespace costmap
{
namespace
{
bool toDouble(const XmlRpc::XmlRpcValue& v, double& out)
{
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble)
  {
    out = static_cast<double>(const_cast<XmlRpc::XmlRpcValue&>(v));
    return true;
  }
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt)
  {
    out = static_cast<int>(const_cast<XmlRpc::XmlRpcValue&>(v));
    return true;
  }
  return false;
}
}  // namespace

LayeredCostmapROS::LayeredCostmapROS(const ros::NodeHandle& nh, tf2_ros::Buffer* tf)
  : nh_(nh), ns_(nh.getNamespace()), tf_(tf)
{
  std::string global_frame;
  bool track_unknown = false;
  nh_.param<std::string>("global_frame", global_frame, "map");
  nh_.param<std::string>("robot_base_frame", robot_base_frame_, "base_link");
  nh_.param("transform_tolerance", transform_tolerance_, 0.3);
  nh_.param("track_unknown_space", track_unknown, false);
  nh_.param("publish_costmap", publish_costmap_, true);
  layered_ = std::make_unique<LayeredCostmap>(global_frame, track_unknown);

  int width = 0;
  int height = 0;
  double resolution = 0.05;
  double origin_x = 0.0;
  double origin_y = 0.0;
  nh_.param("width", width, 0);
  nh_.param("height", height, 0);
  nh_.param("resolution", resolution, 0.05);
  nh_.param("origin_x", origin_x, 0.0);
  nh_.param("origin_y", origin_y, 0.0);
  if (width > 0 && height > 0)
  {
    if (std::isfinite(resolution) && resolution > 0.0)
    {
      layered_->resizeMap(width, height, resolution, origin_x, origin_y);
    }
    else
    {
      errors_.push_back("resolution must be > 0 (got " + std::to_string(resolution) + "), map size not set");
      ROS_ERROR_STREAM("costmap " << ns_ << ": " << errors_.back());
    }
  }
  loadFootprint();
  if (publish_costmap_)
  {
    costmap_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("costmap", 1, true);
  }
  loadPlugins();
}

LayeredCostmapROS::~LayeredCostmapROS()
{
  // the layers must go before the class loader that made them
  layered_.reset();
  loader_.reset();
}

void LayeredCostmapROS::loadFootprint()
{
  XmlRpc::XmlRpcValue fp;
  if (nh_.getParam("footprint", fp) && fp.getType() == XmlRpc::XmlRpcValue::TypeArray && fp.size() > 0)
  {
    std::vector<FootprintPoint> points;
    bool ok = true;
    for (int i = 0; i < fp.size() && ok; ++i)
    {
      FootprintPoint p;
      ok = fp[i].getType() == XmlRpc::XmlRpcValue::TypeArray && fp[i].size() == 2 && toDouble(fp[i][0], p.x) &&
           toDouble(fp[i][1], p.y);
      points.push_back(p);
    }
    std::string error;
    if (ok && validateFootprint(points, error))
    {
      layered_->setFootprint(points);
      return;
    }
    errors_.push_back("footprint must be a list of at least 3 [x, y] pairs (m); using robot_radius");
    ROS_ERROR_STREAM("costmap " << ns_ << ": " << errors_.back());
  }
  double radius = 0.18;
  nh_.param("robot_radius", radius, 0.18);
  if (!std::isfinite(radius) || radius <= 0.0)
  {
    errors_.push_back("robot_radius must be > 0; using 0.18 m");
    ROS_ERROR_STREAM("costmap " << ns_ << ": " << errors_.back());
    radius = 0.18;
  }
  layered_->setFootprint(makeCircleFootprint(radius));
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
  const UpdateReport report = layered_->updateMap(robot_x, robot_y, robot_yaw);
  if (!report.window.empty() || report.resized)
  {
    unpublished_ = true;
  }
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
  if (!publish_costmap_ || !unpublished_ || !layered_->isSizeSet())
  {
    return;
  }
  unpublished_ = false;
  nav_msgs::OccupancyGrid msg;
  toOccupancyGrid(msg);
  costmap_pub_.publish(msg);
}

}  // namespace costmap
}  // namespace e2map
