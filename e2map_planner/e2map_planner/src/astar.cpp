// A* reference planner on the 8-connected cost grid (same integer edge cost as D* Lite).
#include "e2map_planner/astar.hpp"

#include <algorithm>
#include <cstdlib>

namespace e2map
{
void AStar::buildTables()
{
  const std::size_t n = grid_.cells().size();
  const std::uint8_t* costs = grid_.data();
  half_.resize(n);
  half_diag_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    half_[i] = GridCostModel::halfEdgeUnits(costs[i], config_, false);
    half_diag_[i] = GridCostModel::halfEdgeUnits(costs[i], config_, true);
  }
}

void AStar::onCellsChanged(const std::vector<int>& changed)
{
  if (half_.size() != grid_.cells().size())
  {
    return;  // built on the next plan
  }
  const std::uint8_t* costs = grid_.data();
  for (const int i : changed)
  {
    const std::size_t u = static_cast<std::size_t>(i);
    half_[u] = GridCostModel::halfEdgeUnits(costs[u], config_, false);
    half_diag_[u] = GridCostModel::halfEdgeUnits(costs[u], config_, true);
  }
}

void AStar::onReset()
{
  half_.clear();
  half_diag_.clear();
  g_.clear();
  parent_.clear();
  seen_.clear();
  closed_.clear();
  open_.resize(0);
  stamp_ = 0;
  if (has_map_)
  {
    buildTables();
    allocateSearch();  // at setMap, as D* Lite sizes its search arrays: plan() only searches
  }
}

void AStar::allocateSearch()
{
  const std::size_t n = grid_.cells().size();
  g_.assign(n, GridCostModel::kInfinite);
  parent_.assign(n, -1);
  seen_.assign(n, 0);
  closed_.assign(n, 0);
  open_.resize(n);
  stamp_ = 0;
}

namespace
{
// The 8 moves: 4 straight then 4 diagonal (dx, dy).
constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
}  // namespace

void AStar::prepareSearch()
{
  const std::size_t n = grid_.cells().size();
  if (seen_.size() != n)
  {
    allocateSearch();
  }
  if (++stamp_ == 0)
  {  // wrapped: clear the stamps
    std::fill(seen_.begin(), seen_.end(), 0);
    std::fill(closed_.begin(), closed_.end(), 0);
    stamp_ = 1;
  }
  // Per-cell half edge costs F(c), FD(c) (negative: impassable), as in GridCostModel.
  if (half_.size() != n)
  {
    buildTables();
  }
  open_.clear();
}

void AStar::expand(int cv, const Cell& goal)
{
  const int w = grid_.sizeX();
  const int h = grid_.sizeY();
  const std::size_t cu = static_cast<std::size_t>(cv);
  const int64_t cg = g_[cu];
  const int x = cv % w, y = cv / w;
  for (int d = 0; d < 8; ++d)
  {
    const int nx = x + kDx[d], ny = y + kDy[d];
    if (nx < 0 || ny < 0 || nx >= w || ny >= h)
    {
      continue;
    }
    const int nv = ny * w + nx;
    const std::size_t nu = static_cast<std::size_t>(nv);
    if (half_[nu] < 0 || closed_[nu] == stamp_)
    {
      continue;
    }
    int64_t c;
    if (d >= 4)
    {
      if (half_[static_cast<std::size_t>(y * w + nx)] < 0 || half_[static_cast<std::size_t>(ny * w + x)] < 0)
      {
        continue;  // no corner cutting
      }
      c = static_cast<int64_t>(half_diag_[cu]) + half_diag_[nu];
    }
    else
    {
      c = static_cast<int64_t>(half_[cu]) + half_[nu];
    }
    relax(nv, cv, cg + c, GridCostModel::heuristicUnits(nx - goal.x, ny - goal.y));
  }
}

void AStar::relax(int nv, int parent, int64_t ng, int64_t heuristic)
{
  const std::size_t nu = static_cast<std::size_t>(nv);
  const bool fresh = seen_[nu] != stamp_;
  if (!fresh && ng >= g_[nu])
  {
    return;
  }
  seen_[nu] = stamp_;
  g_[nu] = ng;
  parent_[nu] = parent;
  const HeapKey key{ng + heuristic, -ng};
  if (fresh)
  {
    open_.push(nv, key);
  }
  else
  {
    open_.update(nv, key);  // open (not closed): a better g only lowers the key
  }
}

PlanResult AStar::doPlan(const Cell& start, const Cell& goal)
{
  PlanResult result;
  prepareSearch();
  const GridGeometry& geometry = grid_.geometry();
  const int s = cellIndex(geometry, start);
  const int t = cellIndex(geometry, goal);
  // Heap order: smallest f first, ties towards larger g (key [f; -g]).
  g_[static_cast<std::size_t>(s)] = 0;
  parent_[static_cast<std::size_t>(s)] = -1;
  seen_[static_cast<std::size_t>(s)] = stamp_;
  open_.push(s, HeapKey{GridCostModel::heuristicUnits(start.x - goal.x, start.y - goal.y), 0});
  std::size_t expansions = 0;
  bool found = false;
  while (!open_.empty())
  {
    const int cv = open_.top().v;
    open_.pop();
    closed_[static_cast<std::size_t>(cv)] = stamp_;
    ++expansions;
    if (cv == t)
    {
      found = true;
      break;
    }
    if (config_.max_expansions != 0 && expansions >= config_.max_expansions)
    {
      break;
    }
    expand(cv, goal);
  }
  result.expansions = expansions;
  if (!found)
  {
    result.code = PlanStatus::kNoPath;
    result.message = (config_.max_expansions != 0 && expansions >= config_.max_expansions) ?
                         "no path found within max_expansions" :
                         "goal unreachable from start";
    return result;
  }
  for (int v = t; v != -1; v = parent_[static_cast<std::size_t>(v)])
  {
    result.path.push_back(cellOf(geometry, v));
  }
  std::reverse(result.path.begin(), result.path.end());
  result.cost_units = g_[static_cast<std::size_t>(t)];
  result.cost = static_cast<double>(result.cost_units) * grid_.resolution() / GridCostModel::kStraight;
  result.code = PlanStatus::kOk;
  return result;
}

}  // namespace e2map
