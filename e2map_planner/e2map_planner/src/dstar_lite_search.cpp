// D* Lite (Koenig & Likhachev 2002, optimised version of Fig. 4): the search on the padded
// grid (keys, vertex updates, ComputeShortestPath, repair from changed cells).
#include "e2map_planner/dstar_lite.hpp"

#include <algorithm>

namespace e2map
{
namespace
{
constexpr int64_t kInf = GridCostModel::kInfinite;
}  // namespace

int64_t DStarLite::h(int a, int b) const
{
  return GridCostModel::heuristicUnits(a % pw_ - b % pw_, a / pw_ - b / pw_);
}

int64_t DStarLite::edge(int a, int dir) const
{
  const std::size_t ua = static_cast<std::size_t>(a);
  const std::size_t ub = static_cast<std::size_t>(a + offset_[dir]);
  if (half_[ua] < 0 || half_[ub] < 0)
  {
    return kInf;
  }
  if (dir < 4)
  {
    return static_cast<int64_t>(half_[ua]) + half_[ub];
  }
  if (half_[ua + static_cast<std::size_t>(kDx[dir])] < 0 || half_[static_cast<std::size_t>(a + kDy[dir] * pw_)] < 0)
  {
    return kInf;  // no corner cutting
  }
  return static_cast<int64_t>(half_diag_[ua]) + half_diag_[ub];
}

DStarLite::Key DStarLite::calculateKey(int v) const
{
  const int64_t m = std::min(g_[static_cast<std::size_t>(v)], rhs_[static_cast<std::size_t>(v)]);
  return Key{m + h(start_, v) + km_, m};
}

void DStarLite::updateVertex(int v)
{
  const std::size_t u = static_cast<std::size_t>(v);
  if (g_[u] != rhs_[u])
  {
    if (heap_.contains(v))
    {
      heap_.update(v, calculateKey(v));
    }
    else
    {
      heap_.push(v, calculateKey(v));
    }
  }
  else if (heap_.contains(v))
  {
    heap_.remove(v);
  }
}

int64_t DStarLite::bestRhs(int v) const
{
  int64_t best = kInf;
  if (half_[static_cast<std::size_t>(v)] < 0)
  {
    return best;  // every edge of an impassable cell is infinite
  }
  for (int d = 0; d < 8; ++d)
  {
    const int64_t gs = g_[static_cast<std::size_t>(v + offset_[d])];
    if (gs >= kInf)
    {
      continue;
    }
    const int64_t c = edge(v, d) + gs;
    if (c < best)
    {
      best = c;
    }
  }
  return best;
}

bool DStarLite::computeShortestPath(std::size_t work_budget)
{
  const std::size_t su = static_cast<std::size_t>(start_);
  while (!heap_.empty())
  {
    const Key kstart = calculateKey(start_);
    const IndexedHeap::Entry top = heap_.top();
    if (!(keyLess(top.key, kstart) || rhs_[su] > g_[su]))
    {
      break;
    }
    if (work_ > work_budget)
    {
      return false;
    }
    if (config_.max_expansions != 0 && expansions_ >= config_.max_expansions)
    {
      return false;
    }
    const int u = top.v;
    const Key knew = calculateKey(u);
    if (keyLess(top.key, knew))
    {
      heap_.update(u, knew);
      continue;
    }
    ++expansions_;
    work_ += 8;
    if (g_[static_cast<std::size_t>(u)] > rhs_[static_cast<std::size_t>(u)])
    {
      expandOverconsistent(u);
    }
    else
    {
      expandUnderconsistent(u);
    }
  }
  return true;
}

void DStarLite::expandOverconsistent(int u)
{
  // Make u consistent and relax its predecessors.
  const std::size_t uu = static_cast<std::size_t>(u);
  g_[uu] = rhs_[uu];
  heap_.remove(u);
  const int64_t gu = g_[uu];
  for (int d = 0; d < 8; ++d)
  {
    const int s = u + offset_[d];
    if (s == goal_)
    {
      continue;
    }
    const int64_t c = edge(u, d);  // c(s, u) == c(u, s)
    if (c >= kInf)
    {
      continue;
    }
    const int64_t val = c + gu;
    if (val < rhs_[static_cast<std::size_t>(s)])
    {
      rhs_[static_cast<std::size_t>(s)] = val;
      updateVertex(s);
    }
  }
}

void DStarLite::expandUnderconsistent(int u)
{
  // Raise g(u) to infinity and recompute the predecessors that depended on it.
  const std::size_t uu = static_cast<std::size_t>(u);
  const int64_t gold = g_[uu];
  g_[uu] = kInf;
  for (int d = 0; d < 8; ++d)
  {
    const int s = u + offset_[d];
    if (s == goal_)
    {
      continue;
    }
    const int64_t c = edge(u, d);
    if (c >= kInf)
    {
      continue;
    }
    if (rhs_[static_cast<std::size_t>(s)] == c + gold)
    {
      rhs_[static_cast<std::size_t>(s)] = bestRhs(s);
      work_ += 8;
      updateVertex(s);
    }
  }
  if (u != goal_)
  {
    rhs_[uu] = bestRhs(u);
    work_ += 8;
  }
  updateVertex(u);
}

bool DStarLite::applyPendingChanges(std::size_t work_budget)
{
  // Every vertex whose outgoing edges may have changed: the changed cell and its 8 neighbours
  // (a diagonal edge between two neighbours of a changed cell depends on it: corner rule).
  std::vector<int> touched;
  touched.reserve(pending_.size() * 9);
  bool ok = true;
  for (const int p : pending_)
  {
    for (int d = -1; d < 8; ++d)
    {
      const int v = d < 0 ? p : p + offset_[d];
      uint8_t& m = pending_mark_[static_cast<std::size_t>(v)];
      if (m & kTouchedMark)
      {
        continue;
      }
      m |= kTouchedMark;
      touched.push_back(v);
      const int vx = v % pw_, vy = v / pw_;
      if (vx == 0 || vy == 0 || vx == pw_ - 1 || vy == ph_ - 1 || v == goal_)
      {
        continue;  // border cells stay at infinity; rhs(goal) = 0
      }
      rhs_[static_cast<std::size_t>(v)] = bestRhs(v);
      work_ += 8;
      updateVertex(v);
    }
    if (work_ > work_budget)
    {
      ok = false;
      break;
    }
  }
  for (const int v : touched)
  {
    pending_mark_[static_cast<std::size_t>(v)] = 0;
  }
  for (const int p : pending_)
  {
    pending_mark_[static_cast<std::size_t>(p)] = 0;
  }
  pending_.clear();
  pending_near_goal_ = false;
  return ok;
}

void DStarLite::initSearch()
{
  std::fill(g_.begin(), g_.end(), kInf);
  std::fill(rhs_.begin(), rhs_.end(), kInf);
  heap_.clear();
  for (const int p : pending_)
  {
    pending_mark_[static_cast<std::size_t>(p)] = 0;
  }
  pending_.clear();
  pending_near_goal_ = false;
  km_ = 0;
  last_start_ = start_;
  rhs_[static_cast<std::size_t>(goal_)] = 0;
  heap_.push(goal_, Key{h(start_, goal_), 0});
  initialized_ = true;
}

}  // namespace e2map
