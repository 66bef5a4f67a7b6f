// Grid side of the OMPL planner (implementation detail of ompl_planner.cpp, ROS-free and
// OMPL-free): the cost view of the grid, the exact segment traversal shared by the validity
// checks and the objective, and the conversion of an OMPL waypoint path into a cell path.
#pragma once

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "e2map_planner/grid_planner.hpp"

namespace e2map
{
namespace ompl_grid
{
// Geometry shared by the validity checker, motion validator and objective.
struct GridView
{
  const costmap::Costmap2D* grid;
  std::vector<double> factor;  // 1 + f(c), negative = impassable

  bool passable(int x, int y) const { return grid->inside(x, y) && factor[grid->index(x, y)] >= 0.0; }
  double factorAt(int x, int y) const { return factor[grid->index(x, y)]; }
  // World (m) to continuous cell coordinates.
  double u(double wx) const { return (wx - grid->originX()) / grid->resolution(); }
  double v(double wy) const { return (wy - grid->originY()) / grid->resolution(); }
};

// Exact traversal (Amanatides & Woo 1987) of the segment (x0, y0) -> (x1, y1) in cell units.
// visit(cx, cy, t0, t1) is called for every cell the segment touches, with the parameter
// interval inside it; at an exact corner crossing both side cells are visited with t0 == t1.
// Stops early (returning false) when visit returns false.
template <class Visit>
bool traverse(double x0, double y0, double x1, double y1, Visit&& visit)
{
  int cx = static_cast<int>(std::floor(x0));
  int cy = static_cast<int>(std::floor(y0));
  const int ex = static_cast<int>(std::floor(x1));
  const int ey = static_cast<int>(std::floor(y1));
  const double dx = x1 - x0, dy = y1 - y0;
  const int sx = dx > 0 ? 1 : (dx < 0 ? -1 : 0);
  const int sy = dy > 0 ? 1 : (dy < 0 ? -1 : 0);
  double tmx = sx > 0 ? (cx + 1 - x0) / dx : (sx < 0 ? (x0 - cx) / -dx : std::numeric_limits<double>::infinity());
  double tmy = sy > 0 ? (cy + 1 - y0) / dy : (sy < 0 ? (y0 - cy) / -dy : std::numeric_limits<double>::infinity());
  const double tdx = sx != 0 ? 1.0 / std::fabs(dx) : std::numeric_limits<double>::infinity();
  const double tdy = sy != 0 ? 1.0 / std::fabs(dy) : std::numeric_limits<double>::infinity();
  double t = 0.0;
  const int max_steps = std::abs(ex - cx) + std::abs(ey - cy) + 4;
  for (int step = 0; step <= max_steps; ++step)
  {
    const double tn = std::min(1.0, std::min(tmx, tmy));
    if (!visit(cx, cy, t, tn))
    {
      return false;
    }
    if (tn >= 1.0 || (cx == ex && cy == ey))
    {
      return true;
    }
    if (tmx < tmy)
    {
      cx += sx;
      t = tmx;
      tmx += tdx;
    }
    else if (tmy < tmx)
    {
      cy += sy;
      t = tmy;
      tmy += tdy;
    }
    else
    {  // exact corner: touch both side cells, then move diagonally
      if (!visit(cx + sx, cy, tmx, tmx) || !visit(cx, cy + sy, tmx, tmx))
      {
        return false;
      }
      cx += sx;
      cy += sy;
      t = tmx;
      tmx += tdx;
      tmy += tdy;
    }
  }
  return true;
}

/// Waypoints of an OMPL path, world metres.
using Waypoints = std::vector<std::pair<double, double>>;

/// A kNoPath result with its message.
PlanResult noPath(std::string message);

/// The grid path of an OMPL waypoint path: the 4-connected traversal of its segments (a corner
/// crossing goes through a passable side cell, loops removed), with diagonal shortcuts where
/// allowed and cheaper, costed in the grid metric (GridCostModel). kNoPath when a cell on the way
/// is impassable or the chain does not run from start to goal.
PlanResult toCellPath(const GridView& view, const Waypoints& waypoints, const PlannerConfig& config, const Cell& start,
                      const Cell& goal);

}  // namespace ompl_grid
}  // namespace e2map
