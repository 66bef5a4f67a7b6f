// LayeredCostmapROS: the parts costmap_2d's Costmap2DROS has beside the layers: the reset
// services, the footprint topic and the published footprint, and the map update thread.
#include <chrono>
#include <cmath>

#include <geometry_msgs/PolygonStamped.h>
#include <std_srvs/Empty.h>

#include "e2map_core_ros/costmap/footprint_params.hpp"
#include "e2map_core_ros/costmap/layered_costmap_ros.hpp"

namespace e2map
{
namespace costmap
{
void LayeredCostmapROS::advertiseServices()
{
  services_.push_back(nh_.advertiseService<std_srvs::Empty::Request, std_srvs::Empty::Response>(
      "reset_layers", [this](std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
        resetLayers();
        return true;
      }));
  for (const auto& layer : layered_->layers())
  {
    std::weak_ptr<Layer> weak = layer;
    services_.push_back(nh_.advertiseService<std_srvs::Empty::Request, std_srvs::Empty::Response>(
        ros::names::append(layer->name(), "reset"),
        [this, weak](std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
          const std::shared_ptr<Layer> l = weak.lock();
          if (!l)
          {
            return false;
          }
          std::lock_guard<std::recursive_mutex> lock(layered_->mutex());
          l->reset();
          layered_->requestFullUpdate();
          ROS_INFO_STREAM("costmap " << ns_ << ": layer '" << l->name() << "' reset");
          return true;
        }));
  }
}

void LayeredCostmapROS::resetLayers()
{
  layered_->resetLayers();
  ROS_INFO_STREAM("costmap " << ns_ << ": every layer reset");
}

bool LayeredCostmapROS::setUnpaddedFootprint(const std::vector<FootprintPoint>& footprint, std::string& error)
{
  const std::vector<FootprintPoint> padded = padFootprint(footprint, footprint_padding_);
  if (!validateFootprint(footprint, error) || !validateFootprint(padded, error))
  {
    return false;
  }
  std::lock_guard<std::recursive_mutex> lock(layered_->mutex());
  unpadded_footprint_ = footprint;
  layered_->setFootprint(padded);
  layered_->requestFullUpdate();
  return true;
}

std::vector<FootprintPoint> LayeredCostmapROS::unpaddedFootprint() const
{
  std::lock_guard<std::recursive_mutex> lock(layered_->mutex());
  return unpadded_footprint_;
}

void LayeredCostmapROS::footprintCallback(const geometry_msgs::Polygon::ConstPtr& msg)
{
  std::vector<FootprintPoint> points;
  std::string error;
  if (!footprintFromPolygon(*msg, points, error) || !setUnpaddedFootprint(points, error))
  {
    ROS_ERROR_STREAM("costmap " << ns_ << ": footprint from " << footprint_sub_.getTopic() << " refused: " << error);
    return;
  }
  ROS_INFO_STREAM("costmap " << ns_ << ": footprint of " << points.size() << " points from "
                             << footprint_sub_.getTopic());
}

void LayeredCostmapROS::publishFootprint(double x, double y, double yaw)
{
  if (footprint_pub_.getNumSubscribers() == 0)
  {
    return;
  }
  geometry_msgs::PolygonStamped msg;
  msg.header.frame_id = globalFrame();
  msg.header.stamp = ros::Time::now();
  for (const FootprintPoint& p : transformFootprint(x, y, yaw, layered_->footprint()))
  {
    geometry_msgs::Point32 q;
    q.x = static_cast<float>(p.x);
    q.y = static_cast<float>(p.y);
    msg.polygon.points.push_back(q);
  }
  footprint_pub_.publish(msg);
}

void LayeredCostmapROS::startUpdateThread()
{
  if (update_thread_.joinable() || !(update_frequency_ > 0.0))
  {
    return;
  }
  stop_thread_ = false;
  update_thread_ = std::thread([this] { updateLoop(); });
}

void LayeredCostmapROS::stopUpdateThread()
{
  stop_thread_ = true;
  if (update_thread_.joinable())
  {
    update_thread_.join();
  }
}

void LayeredCostmapROS::updateLoop()
{
  const auto period = std::chrono::duration<double>(1.0 / update_frequency_);
  auto next = std::chrono::steady_clock::now();
  while (!stop_thread_ && ros::ok())
  {
    UpdateReport report;
    std::string error;
    if (!updateMap(report, error))
    {
      ROS_WARN_STREAM_THROTTLE(5.0, "costmap " << ns_ << ": not updated: " << error);
    }
    publish();
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    // sleep in short steps so that stopUpdateThread() returns quickly
    while (!stop_thread_ && std::chrono::steady_clock::now() < next)
    {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
}

}  // namespace costmap
}  // namespace e2map
