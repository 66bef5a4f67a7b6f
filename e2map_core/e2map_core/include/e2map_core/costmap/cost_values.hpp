#pragma once
// Cost values of the layered costmap master grid (the costmap_2d conventions, so that
// planners written for costmap_2d read our grid unchanged).

#include <cstdint>

namespace e2map
{
namespace costmap
{
/// Free space: no cost at all.
constexpr std::uint8_t kFreeSpace = 0;
/// Highest cost a traversable cell can have (1..252 are graded costs).
constexpr std::uint8_t kMaxNonObstacle = 252;
/// The robot's centre in this cell puts its footprint into an obstacle (inflation layer).
constexpr std::uint8_t kInscribedInflatedObstacle = 253;
/// An obstacle occupies the cell.
constexpr std::uint8_t kLethalObstacle = 254;
/// Nothing is known about the cell.
constexpr std::uint8_t kNoInformation = 255;

/// True for the costs a planner must never enter (inscribed, lethal, and unknown
/// unless the caller allows unknown space).
inline bool isImpassable(std::uint8_t cost, bool allow_unknown = false)
{
  if (cost == kNoInformation)
  {
    return !allow_unknown;
  }
  return cost >= kInscribedInflatedObstacle;
}

}  // namespace costmap
}  // namespace e2map
