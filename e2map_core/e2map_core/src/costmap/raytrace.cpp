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
}  // namespace

void applyObservation(Costmap2D& grid, const Observation& observation, Bounds& touched)
{
  if (grid.sizeX() == 0 || grid.sizeY() == 0 || !finite(observation.origin))
  {
    return;
  }
  auto in_band = [&](const Point3& p) {
    return finite(p) && p.z >= observation.min_obstacle_height && p.z <= observation.max_obstacle_height;
  };
  if (observation.clearing)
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
  if (observation.marking)
  {
    for (const Point3& p : observation.points)
    {
      if (!in_band(p))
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
}

}  // namespace costmap
}  // namespace e2map
