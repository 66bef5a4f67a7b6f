#include "e2map_core_ros/costmap/inflation_layer.hpp"

#include <pluginlib/class_list_macros.hpp>

#include "e2map_core/costmap/layered_costmap.hpp"

PLUGINLIB_EXPORT_CLASS(e2map::costmap::InflationLayer, e2map::costmap::Layer)

namespace e2map
{
namespace costmap
{
InflationLayer::~InflationLayer()
{
  dsrv_.reset();
}

void InflationLayer::onInitialize()
{
  ros::NodeHandle nh(ns());
  config_.inscribed_radius = layered_costmap_->inscribedRadius();
  nh.param("inflate_unknown", config_.inflate_unknown, false);
  std::string error;
  if (!applyConfig(error))
  {
    ROS_ERROR_STREAM("inflation layer " << name() << ": " << error);
  }
  dsrv_ = std::make_unique<dynamic_reconfigure::Server<e2map_core_ros::InflationLayerConfig>>(nh);
  dsrv_->setCallback([this](e2map_core_ros::InflationLayerConfig& c, uint32_t level) { reconfigure(c, level); });
  current_ = true;
}

void InflationLayer::reconfigure(e2map_core_ros::InflationLayerConfig& config, uint32_t /*level*/)
{
  std::string error;
  if (!setParameters(config.inflation_radius, config.cost_scaling_factor, error))
  {
    ROS_ERROR_STREAM("inflation layer " << name() << ": " << error);
  }
  setEnabled(config.enabled);
}

bool InflationLayer::setParameters(double inflation_radius, double cost_scaling_factor, std::string& error)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const InflationConfig old = config_;
  config_.inflation_radius = inflation_radius;
  config_.cost_scaling_factor = cost_scaling_factor;
  if (!applyConfig(error))
  {
    config_ = old;
    return false;
  }
  return true;
}

bool InflationLayer::applyConfig(std::string& error)
{
  const double resolution =
      layered_costmap_ != nullptr && layered_costmap_->isSizeSet() ? layered_costmap_->costmap().resolution() : 0.05;
  if (!inflator_.configure(config_, resolution, error))
  {
    return false;
  }
  need_full_ = true;
  return true;
}

void InflationLayer::updateBounds(double /*robot_x*/, double /*robot_y*/, double /*robot_yaw*/, Bounds& bounds)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (need_full_)
  {
    bounds = Bounds::infinite();
    need_full_ = false;
    return;
  }
  if (bounds.empty())
  {
    return;
  }
  // lethal cells changed in the box change the costs up to the inflation radius around it
  const double resolution = layered_costmap_->isSizeSet() ? layered_costmap_->costmap().resolution() : 0.05;
  const double margin = inflator_.cellRadius() * resolution;
  bounds.min_x -= margin;
  bounds.min_y -= margin;
  bounds.max_x += margin;
  bounds.max_y += margin;
}

void InflationLayer::updateCosts(Costmap2D& master, const CellWindow& window)
{
  std::lock_guard<std::mutex> lock(mutex_);
  inflator_.inflate(master, window);
}

void InflationLayer::matchSize()
{
  std::lock_guard<std::mutex> lock(mutex_);
  std::string error;
  if (!applyConfig(error))
  {
    ROS_ERROR_STREAM("inflation layer " << name() << ": " << error);
  }
}

void InflationLayer::onFootprintChanged()
{
  std::lock_guard<std::mutex> lock(mutex_);
  config_.inscribed_radius = layered_costmap_->inscribedRadius();
  std::string error;
  if (!applyConfig(error))
  {
    ROS_ERROR_STREAM("inflation layer " << name() << ": " << error);
  }
}

void InflationLayer::reset()
{
  std::lock_guard<std::mutex> lock(mutex_);
  need_full_ = true;
}

}  // namespace costmap
}  // namespace e2map
