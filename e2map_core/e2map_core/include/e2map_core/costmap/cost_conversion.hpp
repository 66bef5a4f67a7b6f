#pragma once
// Conversions from occupancy / emotion values to master costs (ROS-free).
//
// Emotion (Kim et al. 2024, the E2Map cost map published by e2map_server): c in 0..99 is
// the emotion cost, 100 an occupied cell, -1 unknown. The emotion layer writes
//   cost(c) = min(252, round(c * 252 / 99 * weight))   for 0 <= c <= 99
//           = 254 (lethal)                              for c == 100 (and any c > 100)
//           = unknown_cost                              for c < 0 (255, or "leave untouched")

#include <cstdint>

#include "e2map_core/costmap/cost_values.hpp"

namespace e2map
{
namespace costmap
{
/// The emotion rule above. A non-finite or negative weight counts as 0.
std::uint8_t emotionToCost(int value, double weight, std::uint8_t unknown_cost = kNoInformation);

/// Occupancy (nav_msgs/OccupancyGrid value: 0..100, -1 unknown) to cost, as costmap_2d's
/// static layer's interpretValue, comparing the value's byte (-1 is 255): the byte of
/// unknown_cost_value -> 255 if track_unknown else 0; >= lethal_threshold -> 254 (so are the
/// other negative values, bytes 128..254); otherwise 0 when trinary, else
/// floor(value / lethal_threshold * 254).
std::uint8_t occupancyToCost(int value, bool track_unknown, bool trinary, int lethal_threshold = 100,
                             int unknown_cost_value = -1);

}  // namespace costmap
}  // namespace e2map
