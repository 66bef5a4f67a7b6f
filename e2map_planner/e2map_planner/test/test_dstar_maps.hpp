// Map makers shared by the grid planner gtests (fixed seeds, deterministic).
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "e2map_planner/grid_planner.hpp"

namespace e2map
{
namespace test
{
using costmap::Costmap2D;

/// A w x h grid of one value, origin (0, 0).
inline Costmap2D uniformGrid(int w, int h, uint8_t value = 0, double resolution = 1.0)
{
  return Costmap2D(w, h, resolution, 0.0, 0.0, value);
}

/// Linear index of cell (x, y) as the planners' int.
inline int at(const Costmap2D& g, int x, int y)
{
  return static_cast<int>(g.index(x, y));
}

/// Linear index of cell c as the planners' int.
inline int at(const Costmap2D& g, const Cell& c)
{
  return cellIndex(g.geometry(), c);
}

/// Random grid: obstacle_fraction of cells lethal, the rest a smooth-ish random cost 0..200,
/// with the corners (0, 0) and (w-1, h-1) and their neighbourhoods kept free.
inline Costmap2D randomGrid(int w, int h, double obstacle_fraction, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> cost(0, 200);
  Costmap2D g = uniformGrid(w, h, 0, 0.05);
  for (int y = 0; y < h; ++y)
  {
    for (int x = 0; x < w; ++x)
    {
      uint8_t v = u(rng) < 0.5 ? 0 : static_cast<uint8_t>(cost(rng));
      if (u(rng) < obstacle_fraction)
      {
        v = costmap::kLethalObstacle;
      }
      const bool near_corner = (x < 3 && y < 3) || (x >= w - 3 && y >= h - 3);
      g.setCost(x, y, near_corner ? 0 : v);
    }
  }
  return g;
}

/// Changes for a square blob of side 2r+1 around (cx, cy) set to value (clipped to the grid).
inline std::vector<CellUpdate> blob(const Costmap2D& g, int cx, int cy, int r, uint8_t value)
{
  std::vector<CellUpdate> out;
  for (int y = cy - r; y <= cy + r; ++y)
  {
    for (int x = cx - r; x <= cx + r; ++x)
    {
      if (g.inside(x, y))
      {
        out.push_back(CellUpdate{at(g, x, y), value});
      }
    }
  }
  return out;
}

/// True when path is a start..goal chain of allowed 8-neighbour moves through passable cells.
inline bool validPath(const Costmap2D& g, const PlannerConfig& c, const std::vector<Cell>& path, const Cell& start,
                      const Cell& goal)
{
  if (path.empty() || path.front() != start || path.back() != goal)
  {
    return false;
  }
  const GridCostModel model(g, c);
  for (const Cell& p : path)
  {
    if (!inside(g.geometry(), p) || !model.passable(at(g, p)))
    {
      return false;
    }
  }
  return path.size() == 1 || std::isfinite(model.pathCost(path));
}

}  // namespace test
}  // namespace e2map
