#include "e2map_core/costmap/cost_conversion.hpp"

#include <algorithm>
#include <cmath>

namespace e2map
{
namespace costmap
{
std::uint8_t emotionToCost(int value, double weight, std::uint8_t unknown_cost)
{
  if (value < 0)
  {
    return unknown_cost;
  }
  if (value >= 100)
  {
    return kLethalObstacle;
  }
  if (!std::isfinite(weight) || weight < 0.0)
  {
    weight = 0.0;
  }
  const double cost = std::round(value * static_cast<double>(kMaxNonObstacle) / 99.0 * weight);
  return static_cast<std::uint8_t>(std::min(cost, static_cast<double>(kMaxNonObstacle)));
}

std::uint8_t occupancyToCost(int value, bool track_unknown, bool trinary, int lethal_threshold, int unknown_cost_value)
{
  const int byte = value & 0xFF;
  if (byte == (unknown_cost_value & 0xFF))
  {
    return track_unknown ? kNoInformation : kFreeSpace;
  }
  lethal_threshold = std::max(1, std::min(lethal_threshold, 100));
  if (byte >= lethal_threshold)
  {
    return kLethalObstacle;
  }
  if (trinary)
  {
    return kFreeSpace;
  }
  const double cost = std::floor(static_cast<double>(byte) / lethal_threshold * kLethalObstacle);
  return static_cast<std::uint8_t>(std::min(cost, static_cast<double>(kMaxNonObstacle)));
}

}  // namespace costmap
}  // namespace e2map
