#pragma once
// Marking and clearing of an obstacle grid from sensor points (ROS-free core of the
// obstacle layer): clearing traces each ray from the sensor origin with Bresenham's line
// algorithm and frees every cell before the end cell (up to raytrace_range), marking sets
// the end cell lethal when the point is within obstacle_range of the sensor.

#include <cmath>
#include <cstdlib>
#include <vector>

#include "e2map_core/costmap/costmap_2d.hpp"

namespace e2map
{
namespace costmap
{
/// A sensor point in the global frame, metres.
struct Point3
{
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

/// One sensor reading transformed into the global frame.
struct Observation
{
  Point3 origin;                     ///< sensor origin, m
  std::vector<Point3> points;        ///< obstacle points (marked and/or cleared up to), m
  std::vector<Point3> free_rays;     ///< end points of rays that hit nothing (cleared only), m
  bool marking = true;               ///< mark the points
  bool clearing = true;              ///< clear along the rays
  double obstacle_range = 2.5;       ///< m, points farther from the origin are not marked
  double raytrace_range = 3.0;       ///< m, rays are cleared at most this far
  double min_obstacle_height = 0.0;  ///< m, points below are ignored
  double max_obstacle_height = 2.0;  ///< m, points above are ignored
};

/// Visit the cells of the line from (x0, y0) to (x1, y1) with Bresenham's algorithm,
/// both ends included, calling visit(ix, iy) for each; stops early when visit returns false.
template <typename Visit>
void bresenhamLine(int x0, int y0, int x1, int y1, Visit visit)
{
  const int dx = std::abs(x1 - x0);
  const int dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1;
  const int sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  int x = x0;
  int y = y0;
  while (true)
  {
    if (!visit(x, y))
    {
      return;
    }
    if (x == x1 && y == y1)
    {
      return;
    }
    const int e2 = 2 * err;
    if (e2 >= dy)
    {
      err += dy;
      x += sx;
    }
    if (e2 <= dx)
    {
      err += dx;
      y += sy;
    }
  }
}

/// Apply one observation to `grid` (clearing first, then marking), growing `touched` by
/// every cell whose value changed. Clearing writes kFreeSpace, marking kLethalObstacle.
/// Points outside the height band or non-finite are ignored; an origin outside the grid
/// clears only the part of each ray inside it.
void applyObservation(Costmap2D& grid, const Observation& observation, Bounds& touched);

/// Apply a set of observations as costmap_2d's obstacle layer does in one cycle: first the
/// clearing of every clearing observation, then the marking of every marking one (so a kept
/// observation, re-applied each cycle under observation_persistence, stays marked even when a
/// newer one clears through it).
void applyObservations(Costmap2D& grid, const std::vector<const Observation*>& observations, Bounds& touched);

}  // namespace costmap
}  // namespace e2map
