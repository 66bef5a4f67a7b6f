#include "e2map_core_ros/conversions.hpp"

#include <cmath>
#include <stdexcept>

namespace e2map
{
namespace ros_conversions
{
namespace
{
void requireSize(std::size_t got, const GridGeometry& geometry, const char* what)
{
  if (got != geometry.size())
  {
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(got) + " values for a " +
                                std::to_string(geometry.width()) + " x " + std::to_string(geometry.height()) + " grid");
  }
}
}  // namespace

nav_msgs::MapMetaData toMapMetaData(const GridGeometry& geometry, const ros::Time& load_time)
{
  nav_msgs::MapMetaData info;
  info.map_load_time = load_time;
  info.resolution = static_cast<float>(geometry.resolution());
  info.width = static_cast<uint32_t>(geometry.width());
  info.height = static_cast<uint32_t>(geometry.height());
  info.origin.position.x = geometry.originX();
  info.origin.position.y = geometry.originY();
  info.origin.position.z = 0.0;
  info.origin.orientation.x = 0.0;
  info.origin.orientation.y = 0.0;
  info.origin.orientation.z = 0.0;
  info.origin.orientation.w = 1.0;
  return info;
}

std::string fromMapMetaData(const nav_msgs::MapMetaData& info, GridGeometry& geometry)
{
  const auto& q = info.origin.orientation;
  if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z) || !std::isfinite(q.w))
  {
    return "origin orientation is not finite";
  }
  // Accept identity (and the unnormalised all-zero quaternion some publishers send) only.
  const bool identity = std::abs(q.x) < 1e-9 && std::abs(q.y) < 1e-9 && std::abs(q.z) < 1e-9 &&
                        (std::abs(std::abs(q.w) - 1.0) < 1e-6 || std::abs(q.w) < 1e-12);
  if (!identity)
  {
    return "origin is rotated (only yaw 0 grids are supported)";
  }
  if (info.width > 1000000u || info.height > 1000000u)
  {
    return "grid size " + std::to_string(info.width) + " x " + std::to_string(info.height) + " is too large";
  }
  const GridGeometry candidate(info.resolution, info.origin.position.x, info.origin.position.y,
                               static_cast<int>(info.width), static_cast<int>(info.height));
  const std::string problem = candidate.validate();
  if (!problem.empty())
  {
    return problem;
  }
  geometry = candidate;
  return "";
}

nav_msgs::OccupancyGrid toOccupancyGrid(const GridGeometry& geometry, const std::vector<int8_t>& cost,
                                        const std_msgs::Header& header)
{
  requireSize(cost.size(), geometry, "cost grid");
  nav_msgs::OccupancyGrid grid;
  grid.header = header;
  grid.info = toMapMetaData(geometry, header.stamp);
  grid.data = cost;
  return grid;
}

map_msgs::OccupancyGridUpdate toOccupancyGridUpdate(const GridGeometry& geometry, const std::vector<int8_t>& cost,
                                                    const CellWindow& window, const std_msgs::Header& header)
{
  requireSize(cost.size(), geometry, "cost grid");
  map_msgs::OccupancyGridUpdate update;
  update.header = header;
  const CellWindow w = geometry.clip(window);
  if (w.empty())
  {
    update.x = 0;
    update.y = 0;
    update.width = 0;
    update.height = 0;
    return update;
  }
  update.x = w.min_x;
  update.y = w.min_y;
  update.width = static_cast<uint32_t>(w.width());
  update.height = static_cast<uint32_t>(w.height());
  update.data.resize(w.area());
  std::size_t k = 0;
  for (int iy = w.min_y; iy < w.max_y; ++iy)
  {
    const std::size_t row = geometry.index(w.min_x, iy);
    for (int ix = 0; ix < w.width(); ++ix)
    {
      update.data[k++] = cost[row + static_cast<std::size_t>(ix)];
    }
  }
  return update;
}

std::string applyOccupancyGridUpdate(const map_msgs::OccupancyGridUpdate& update, nav_msgs::OccupancyGrid& grid)
{
  const std::size_t n = static_cast<std::size_t>(update.width) * static_cast<std::size_t>(update.height);
  if (update.data.size() != n)
  {
    return "update holds " + std::to_string(update.data.size()) + " values for a " + std::to_string(update.width) +
           " x " + std::to_string(update.height) + " window";
  }
  if (n == 0)
  {
    return "";
  }
  if (update.x < 0 || update.y < 0 || static_cast<uint64_t>(update.x) + update.width > grid.info.width ||
      static_cast<uint64_t>(update.y) + update.height > grid.info.height)
  {
    return "update window (" + std::to_string(update.x) + ", " + std::to_string(update.y) + ", " +
           std::to_string(update.width) + " x " + std::to_string(update.height) + ") lies outside the " +
           std::to_string(grid.info.width) + " x " + std::to_string(grid.info.height) + " grid";
  }
  if (grid.data.size() != static_cast<std::size_t>(grid.info.width) * grid.info.height)
  {
    return "grid data size does not match its info";
  }
  std::size_t k = 0;
  for (uint32_t r = 0; r < update.height; ++r)
  {
    const std::size_t row =
        (static_cast<std::size_t>(update.y) + r) * grid.info.width + static_cast<std::size_t>(update.x);
    for (uint32_t c = 0; c < update.width; ++c)
    {
      grid.data[row + c] = update.data[k++];
    }
  }
  return "";
}

e2map_msgs::EmotionGrid toEmotionGrid(const GridGeometry& geometry, const std::vector<float>& field, float max_value,
                                      const std_msgs::Header& header)
{
  requireSize(field.size(), geometry, "emotion field");
  e2map_msgs::EmotionGrid msg;
  msg.header = header;
  msg.info = toMapMetaData(geometry, header.stamp);
  msg.max_value = max_value;
  msg.data = field;
  return msg;
}

std::string fromEmotionGrid(const e2map_msgs::EmotionGrid& msg, GridGeometry& geometry, std::vector<float>& field)
{
  GridGeometry g;
  const std::string problem = fromMapMetaData(msg.info, g);
  if (!problem.empty())
  {
    return problem;
  }
  if (msg.data.size() != g.size())
  {
    return "emotion grid holds " + std::to_string(msg.data.size()) + " values for a " + std::to_string(g.width()) +
           " x " + std::to_string(g.height()) + " grid";
  }
  for (std::size_t i = 0; i < msg.data.size(); ++i)
  {
    if (!std::isfinite(msg.data[i]) || msg.data[i] < 0.0f)
    {
      return "emotion value at index " + std::to_string(i) + " is negative or not finite";
    }
  }
  geometry = g;
  field = msg.data;
  return "";
}

}  // namespace ros_conversions
}  // namespace e2map
