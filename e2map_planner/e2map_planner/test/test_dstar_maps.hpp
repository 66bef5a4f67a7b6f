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
/// A w x h grid of one value.
inline CostGrid uniformGrid(int w, int h, uint8_t value = 0, double resolution = 1.0)
{
  CostGrid g;
  g.width = w;
  g.height = h;
  g.resolution = resolution;
  g.costs.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), value);
  return g;
}

/// Random grid: obstacle_fraction of cells LETHAL, the rest a smooth-ish random cost 0..200,
/// with the corners (0, 0) and (w-1, h-1) and their neighbourhoods kept free.
inline CostGrid randomGrid(int w, int h, double obstacle_fraction, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> cost(0, 200);
  CostGrid g = uniformGrid(w, h, 0, 0.05);
  for (int y = 0; y < h; ++y)
  {
    for (int x = 0; x < w; ++x)
    {
      uint8_t v = u(rng) < 0.5 ? 0 : static_cast<uint8_t>(cost(rng));
      if (u(rng) < obstacle_fraction)
      {
        v = CostGrid::LETHAL;
      }
      const bool near_corner = (x < 3 && y < 3) || (x >= w - 3 && y >= h - 3);
      g.costs[static_cast<std::size_t>(g.index(x, y))] = near_corner ? 0 : v;
    }
  }
  return g;
}

/// Changes for a square blob of side 2r+1 around (cx, cy) set to value (clipped to the grid).
inline std::vector<CellUpdate> blob(const CostGrid& g, int cx, int cy, int r, uint8_t value)
{
  std::vector<CellUpdate> out;
  for (int y = cy - r; y <= cy + r; ++y)
  {
    for (int x = cx - r; x <= cx + r; ++x)
    {
      if (g.inside(x, y))
      {
        out.push_back(CellUpdate{g.index(x, y), value});
      }
    }
  }
  return out;
}

/// True when path is a start..goal chain of allowed 8-neighbour moves through passable cells.
inline bool validPath(const CostGrid& g, const PlannerConfig& c, const std::vector<Cell>& path,
                      const Cell& start, const Cell& goal)
{
  if (path.empty() || path.front() != start || path.back() != goal)
  {
    return false;
  }
  const GridCostModel model(g, c);
  for (const Cell& p : path)
  {
    if (!g.inside(p) || !model.passable(g.index(p)))
    {
      return false;
    }
  }
  return path.size() == 1 || std::isfinite(model.pathCost(path));
}

}  // namespace test
}  // namespace e2map
