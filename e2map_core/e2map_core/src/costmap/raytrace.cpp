#include "e2map_core/costmap/raytrace.hpp"

#include <algorithm>
#include <cmath>

namespace e2map
{
namespace costmap
{
namespace
{
bool finite(const Point3& p)
{
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

void setCell(Costmap2D& grid, int ix, int iy, std::uint8_t value, Bounds& touched)
{
  if (grid.cost(ix, iy) != value)
  {
    grid.setCost(ix, iy, value);
    touched.expand(grid.windowToBounds(CellWindow{ix, iy, ix + 1, iy + 1}));
  }
}

// Clear the cells of the ray origin -> end (end cell excluded when `keep_end`), at most
// `range` metres long, inside the grid.
void clearRay(Costmap2D& grid, const Point3& origin, const Point3& end, double range, bool keep_end, Bounds& touched)
{
  double ex = end.x;
  double ey = end.y;
  const double dist = std::hypot(ex - origin.x, ey - origin.y);
  bool truncated = false;
  if (dist > range)
  {
    if (dist <= 0.0)
    {
      return;
    }
    const double s = range / dist;
    ex = origin.x + (ex - origin.x) * s;
    ey = origin.y + (ey - origin.y) * s;
    truncated = true;
  }
  int x0;
  int y0;
  int x1;
  int y1;
  grid.worldToMapNoBounds(origin.x, origin.y, x0, y0);
  grid.worldToMapNoBounds(ex, ey, x1, y1);
  const bool skip_end = keep_end && !truncated;
  bresenhamLine(x0, y0, x1, y1, [&](int x, int y) {
    if (skip_end && x == x1 && y == y1)
    {
      return false;
    }
    if (grid.inside(x, y))
    {
      setCell(grid, x, y, kFreeSpace, touched);
    }
    return true;
  });
}

// The clearing half of applyObservation.
void clearObservation(Costmap2D& grid, const Observation& observation, Bounds& touched)
{
  for (const Point3& p : observation.points)
  {
    if (finite(p))
    {
      clearRay(grid, observation.origin, p, observation.raytrace_range, true, touched);
    }
  }
  for (const Point3& p : observation.free_rays)
  {
    if (finite(p))
    {
      clearRay(grid, observation.origin, p, observation.raytrace_range, false, touched);
    }
  }
}

// The marking half of applyObservation.
void markObservation(Costmap2D& grid, const Observation& observation, Bounds& touched)
{
  for (const Point3& p : observation.points)
  {
    if (!finite(p) || p.z < observation.min_obstacle_height || p.z > observation.max_obstacle_height)
    {
      continue;
    }
    if (std::hypot(p.x - observation.origin.x, p.y - observation.origin.y) > observation.obstacle_range)
    {
      continue;
    }
    int ix;
    int iy;
    if (grid.worldToMap(p.x, p.y, ix, iy))
    {
      setCell(grid, ix, iy, kLethalObstacle, touched);
    }
  }
}

bool usable(const Costmap2D& grid, const Observation& observation)
{
  return grid.sizeX() > 0 && grid.sizeY() > 0 && finite(observation.origin);
}
}  // namespace

void applyObservation(Costmap2D& grid, const Observation& observation, Bounds& touched)
{
  if (!usable(grid, observation))
  {
    return;
  }
  if (observation.clearing)
  {
    clearObservation(grid, observation, touched);
  }
  if (observation.marking)
  {
    markObservation(grid, observation, touched);
  }
}

void applyObservations(Costmap2D& grid, const std::vector<const Observation*>& observations, Bounds& touched)
{
  for (const Observation* o : observations)
  {
    if (o->clearing && usable(grid, *o))
    {
      clearObservation(grid, *o, touched);
    }
  }
  for (const Observation* o : observations)
  {
    if (o->marking && usable(grid, *o))
    {
      markObservation(grid, *o, touched);
    }
  }
}

}  // namespace costmap
}  // namespace e2map
