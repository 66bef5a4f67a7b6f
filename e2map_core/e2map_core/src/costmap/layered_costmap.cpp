#include "e2map_core/costmap/layered_costmap.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace e2map
{
namespace costmap
{
LayeredCostmap::LayeredCostmap(std::string global_frame, bool track_unknown)
  : global_frame_(std::move(global_frame)), track_unknown_(track_unknown)
{
  master_.setDefaultValue(track_unknown_ ? kNoInformation : kFreeSpace);
  setFootprint(makeCircleFootprint(0.18));
}

void LayeredCostmap::addLayer(std::shared_ptr<Layer> layer)
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  if (layer)
  {
    layers_.push_back(std::move(layer));
    full_update_ = true;
  }
}

void LayeredCostmap::resizeMap(int size_x, int size_y, double resolution, double origin_x, double origin_y)
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  master_.resize(size_x, size_y, resolution, origin_x, origin_y);
  pending_changed_.clear();
  pending_flag_.assign(static_cast<std::size_t>(master_.sizeX()) * static_cast<std::size_t>(master_.sizeY()), 0);
  full_update_ = true;
  resized_since_report_ = true;
  resized_since_take_ = true;
  ++geometry_version_;
  for (const auto& layer : layers_)
  {
    layer->matchSize();
  }
}

void LayeredCostmap::requestFullUpdate()
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  full_update_ = true;
}

void LayeredCostmap::setRollingWindow(bool rolling)
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  rolling_window_ = rolling;
}

void LayeredCostmap::resetLayers()
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  for (const auto& layer : layers_)
  {
    layer->reset();
  }
  full_update_ = true;
}

void LayeredCostmap::followRobot(double robot_x, double robot_y)
{
  const double old_x = master_.originX();
  const double old_y = master_.originY();
  master_.updateOrigin(robot_x - master_.sizeInMetersX() / 2.0, robot_y - master_.sizeInMetersY() / 2.0);
  if (master_.originX() == old_x && master_.originY() == old_y)
  {
    return;
  }
  pending_changed_.clear();
  std::fill(pending_flag_.begin(), pending_flag_.end(), 0);
  full_update_ = true;
  resized_since_report_ = true;
  resized_since_take_ = true;
  ++geometry_version_;
  for (const auto& layer : layers_)
  {
    layer->onOriginChanged();
  }
}

bool LayeredCostmap::isCurrent() const
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  for (const auto& layer : layers_)
  {
    if (layer->isEnabled() && !layer->isCurrent())
    {
      return false;
    }
  }
  return true;
}

UpdateReport LayeredCostmap::updateMap(double robot_x, double robot_y, double robot_yaw)
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  UpdateReport report;
  if (rolling_window_ && isSizeSet() && std::isfinite(robot_x) && std::isfinite(robot_y))
  {
    followRobot(robot_x, robot_y);
  }
  const CellWindow window = collectDirtyWindow(robot_x, robot_y, robot_yaw);
  report.resized = resized_since_report_;
  resized_since_report_ = false;
  report.window = window;
  last_window_ = window;
  cycle_changed_.clear();
  if (!window.empty())
  {
    redrawWindow(window);
    recordChangedCells(window);
  }
  report.changed_cells = cycle_changed_.size();
  report.current = isCurrent();
  if (callback_ && (!window.empty() || report.resized))
  {
    callback_(report, cycle_changed_);
  }
  return report;
}

CellWindow LayeredCostmap::collectDirtyWindow(double robot_x, double robot_y, double robot_yaw)
{
  // bounds from every enabled layer (a layer that was switched on or off dirties all)
  Bounds bounds;
  const std::uint64_t version_before = geometry_version_;
  for (const auto& layer : layers_)
  {
    if (layer->takeEnabledChange())
    {
      full_update_ = true;
    }
    if (layer->isEnabled())
    {
      layer->updateBounds(robot_x, robot_y, robot_yaw, bounds);
    }
  }
  if (geometry_version_ != version_before)
  {
    full_update_ = true;  // a layer resized the master during its updateBounds
  }
  const CellWindow window = master_.clip(full_update_ ? master_.fullWindow() : master_.boundsToWindow(bounds));
  full_update_ = false;
  return window;
}

void LayeredCostmap::redrawWindow(const CellWindow& window)
{
  // remember the window, reset it, let every layer write its costs
  const int w = window.width();
  before_.resize(window.area());
  for (int iy = window.min_y; iy < window.max_y; ++iy)
  {
    const std::uint8_t* row = master_.data() + master_.index(window.min_x, iy);
    std::copy(row, row + w, before_.begin() + static_cast<std::ptrdiff_t>((iy - window.min_y) * w));
  }
  master_.resetWindow(window);
  for (const auto& layer : layers_)
  {
    if (layer->isEnabled())
    {
      layer->updateCosts(master_, window);
    }
  }
}

void LayeredCostmap::recordChangedCells(const CellWindow& window)
{
  // exact list of changed cells (ascending linear index), then the pending list for takeChangedCells
  const int w = window.width();
  for (int iy = window.min_y; iy < window.max_y; ++iy)
  {
    const std::size_t base = master_.index(window.min_x, iy);
    const std::uint8_t* row = master_.data() + base;
    const std::uint8_t* old = before_.data() + static_cast<std::size_t>((iy - window.min_y) * w);
    for (int k = 0; k < w; ++k)
    {
      if (row[k] != old[k])
      {
        cycle_changed_.push_back(base + static_cast<std::size_t>(k));
      }
    }
  }
  if (pending_flag_.size() != master_.cells().size())
  {
    pending_flag_.assign(master_.cells().size(), 0);
  }
  if (resized_since_take_)
  {
    return;
  }
  for (std::size_t i : cycle_changed_)
  {
    if (pending_flag_[i] == 0)
    {
      pending_flag_[i] = 1;
      pending_changed_.push_back(i);
    }
  }
}

std::vector<std::size_t> LayeredCostmap::takeChangedCells(bool* resized)
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  if (resized != nullptr)
  {
    *resized = resized_since_take_;
  }
  resized_since_take_ = false;
  std::vector<std::size_t> out;
  out.swap(pending_changed_);
  for (std::size_t i : out)
  {
    pending_flag_[i] = 0;
  }
  std::sort(out.begin(), out.end());
  return out;
}

void LayeredCostmap::setUpdateCallback(
    std::function<void(const UpdateReport&, const std::vector<std::size_t>&)> callback)
{
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  callback_ = std::move(callback);
}

void LayeredCostmap::notifyNewData(const Layer& layer)
{
  std::lock_guard<std::mutex> lock(new_data_mutex_);
  if (new_data_callback_)
  {
    new_data_callback_(layer.name());
  }
}

void LayeredCostmap::setNewDataCallback(std::function<void(const std::string& layer)> callback)
{
  std::lock_guard<std::mutex> lock(new_data_mutex_);
  new_data_callback_ = std::move(callback);
}

bool LayeredCostmap::setFootprint(const std::vector<FootprintPoint>& footprint)
{
  std::string error;
  if (!validateFootprint(footprint, error))
  {
    return false;
  }
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  footprint_ = footprint;
  inscribed_radius_ = costmap::inscribedRadius(footprint_);
  circumscribed_radius_ = costmap::circumscribedRadius(footprint_);
  for (const auto& layer : layers_)
  {
    layer->onFootprintChanged();
  }
  return true;
}

}  // namespace costmap
}  // namespace e2map
