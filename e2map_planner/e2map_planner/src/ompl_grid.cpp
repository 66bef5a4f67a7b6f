// Grid side of the OMPL planner: OMPL waypoint path -> 8-connected cell path.
#include "ompl_grid.hpp"

namespace e2map
{
namespace ompl_grid
{
namespace
{
bool diagonalNeighbours(const Cell& a, const Cell& b)
{
  return std::abs(a.x - b.x) == 1 && std::abs(a.y - b.y) == 1;
}

// Cell chain of a waypoint path: 4-connected traversal of each segment (a corner crossing goes
// through a passable side cell), loops cut back to the first visit.
class CellChain
{
public:
  explicit CellChain(const GridView& view) : view_(view), pos_(view.grid->cells().size(), -1) {}

  /// Adds every segment; false when a cell on the way is impassable.
  bool build(const Waypoints& waypoints)
  {
    for (std::size_t i = 1; i < waypoints.size() && !blocked_; ++i)
    {
      addSegment(view_.u(waypoints[i - 1].first), view_.v(waypoints[i - 1].second), view_.u(waypoints[i].first),
                 view_.v(waypoints[i].second));
    }
    return !blocked_;
  }
  const std::vector<Cell>& cells() const { return chain_; }

private:
  void addSegment(double x0, double y0, double x1, double y1)
  {
    bool have_prev = false;
    Cell prev;
    traverse(x0, y0, x1, y1, [&](int cx, int cy, double t0, double t1) {
      if (t1 <= t0 && have_prev)
      {
        return true;  // corner touch: the side cells are added below when needed
      }
      const Cell c{cx, cy};
      if (have_prev && diagonalNeighbours(prev, c))
      {
        // Corner crossing: go through a passable side cell (the validator checked both).
        if (view_.passable(c.x, prev.y))
        {
          push(c.x, prev.y);
        }
        else
        {
          push(prev.x, c.y);
        }
      }
      push(cx, cy);
      prev = c;
      have_prev = true;
      return !blocked_;
    });
  }

  void push(int cx, int cy)
  {
    const Cell c{cx, cy};
    if (!chain_.empty() && chain_.back() == c)
    {
      return;
    }
    if (!view_.passable(cx, cy))
    {
      blocked_ = true;
      return;
    }
    const std::size_t i = view_.grid->index(cx, cy);
    if (pos_[i] >= 0)
    {  // loop: cut back to the first visit
      const std::size_t keep = static_cast<std::size_t>(pos_[i]) + 1;
      for (std::size_t k = keep; k < chain_.size(); ++k)
      {
        pos_[view_.grid->index(chain_[k].x, chain_[k].y)] = -1;
      }
      chain_.resize(keep);
      return;
    }
    pos_[i] = static_cast<int>(chain_.size());
    chain_.push_back(c);
  }

  const GridView& view_;
  std::vector<Cell> chain_;
  std::vector<int> pos_;  // position in chain_ per cell, -1 = not in it
  bool blocked_{false};
};

// Replaces a straight-straight corner by the diagonal step where that is allowed and cheaper.
std::vector<Cell> diagonalShortcuts(const std::vector<Cell>& chain, const GridGeometry& geometry,
                                    const GridCostModel& model)
{
  std::vector<Cell> out;
  out.reserve(chain.size());
  for (const Cell& c : chain)
  {
    if (out.size() >= 2 && diagonalNeighbours(out[out.size() - 2], c))
    {
      const int a = cellIndex(geometry, out[out.size() - 2]);
      const int m = cellIndex(geometry, out.back());
      const int b = cellIndex(geometry, c);
      if (model.edgeCost(a, b) < model.edgeCost(a, m) + model.edgeCost(m, b))
      {
        out.back() = c;
        continue;
      }
    }
    out.push_back(c);
  }
  return out;
}

}  // namespace

PlanResult noPath(std::string message)
{
  PlanResult r;
  r.code = PlanStatus::kNoPath;
  r.message = std::move(message);
  return r;
}

// The grid path of an OMPL waypoint path: its cell chain with diagonal shortcuts, costed in the
// grid metric (GridCostModel).
PlanResult toCellPath(const GridView& view, const Waypoints& waypoints, const PlannerConfig& config, const Cell& start,
                      const Cell& goal)
{
  CellChain chain(view);
  if (!chain.build(waypoints) || chain.cells().empty() || chain.cells().front() != start ||
      chain.cells().back() != goal)
  {
    return noPath("OMPL path could not be converted into a collision-free cell path");
  }
  const GridCostModel model(*view.grid, config);
  PlanResult result;
  result.path = diagonalShortcuts(chain.cells(), view.grid->geometry(), model);
  result.cost_units = model.pathUnits(result.path);
  result.cost = model.toMetres(result.cost_units);
  if (result.cost_units >= GridCostModel::kInfinite)
  {
    result.path.clear();
    result.code = PlanStatus::kNoPath;
    result.message = "OMPL path converted into an invalid cell path";
    return result;
  }
  result.code = PlanStatus::kOk;
  return result;
}

}  // namespace ompl_grid
}  // namespace e2map
