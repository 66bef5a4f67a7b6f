#pragma once
// The one set of cell cost values of the E2Map C++ stack: the layered costmap master grid,
// the global planners (e2map_planner GridPlanner, A*, D* Lite, OMPL) and the MPPI critics all
// use these (the costmap_2d conventions, so that planners written for costmap_2d read our grid
// unchanged):
//   0 free, 1..252 graded cost (emotion, inflation), 253 inscribed, 254 lethal, 255 unknown.

#include <algorithm>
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

/// The one normalisation of a cell cost into planner cost:
///   scale * min(cost, kMaxNonObstacle) / kMaxNonObstacle,
/// i.e. the graded cost as a fraction 0..1 of the highest traversable cost (costs above 252 weigh
/// like 252), times `scale` (the planners' cost_weight; 1 for the MPPI cost map critic). The
/// product is formed before the division, so that the planners' integer edge costs and the
/// critics' float tables are reproducible bit for bit. T is float or double.
template <typename T>
inline T normalizedCost(T cost, T scale = T(1))
{
  return scale * std::min(cost, static_cast<T>(kMaxNonObstacle)) / static_cast<T>(kMaxNonObstacle);
}

}  // namespace costmap
}  // namespace e2map
