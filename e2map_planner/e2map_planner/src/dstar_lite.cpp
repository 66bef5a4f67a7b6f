// D* Lite (Koenig & Likhachev 2002, optimised version) on the 8-connected cost grid.
#include "e2map_planner/dstar_lite.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace e2map
{
namespace
{
constexpr int64_t kInf = GridCostModel::kInfinite;
// Direction order: 4 straight then 4 diagonal moves (dx, dy).
constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
constexpr uint8_t kPending = 1;   // cell is in pending_
constexpr uint8_t kTouched = 2;   // vertex rhs already recomputed in this repair
}  // namespace

// ------------------------------------------------------------------ tables

void DStarLite::buildTables()
{
  pw_ = grid_.width + 2;
  ph_ = grid_.height + 2;
  const std::size_t n = static_cast<std::size_t>(pw_) * static_cast<std::size_t>(ph_);
  for (int d = 0; d < 8; ++d)
  {
    offset_[d] = kDy[d] * pw_ + kDx[d];
  }
  half_.assign(n, -1);
  half_diag_.assign(n, -1);
  for (int y = 0; y < grid_.height; ++y)
  {
    for (int x = 0; x < grid_.width; ++x)
    {
      const uint8_t v = grid_.costs[static_cast<std::size_t>(grid_.index(x, y))];
      const std::size_t p = static_cast<std::size_t>((y + 1) * pw_ + x + 1);
      half_[p] = GridCostModel::halfEdgeUnits(v, config_, false);
      half_diag_[p] = GridCostModel::halfEdgeUnits(v, config_, true);
    }
  }
  g_.assign(n, kInf);
  rhs_.assign(n, kInf);
  heap_.resize(n);
  pending_.clear();
  pending_mark_.assign(n, 0);
  pending_near_goal_ = false;
}

void DStarLite::onReset()
{
  initialized_ = false;
  scratch_reason_ = "config/map reset";
  if (has_map_)
  {
    buildTables();
  }
}

void DStarLite::onCellsChanged(const std::vector<int>& changed)
{
  const double r2 = config_.goal_vicinity_cells * config_.goal_vicinity_cells;
  for (const int i : changed)
  {
    const Cell c = grid_.cell(i);
    const int p = pad(c);
    const uint8_t v = grid_.costs[static_cast<std::size_t>(i)];
    half_[static_cast<std::size_t>(p)] = GridCostModel::halfEdgeUnits(v, config_, false);
    half_diag_[static_cast<std::size_t>(p)] = GridCostModel::halfEdgeUnits(v, config_, true);
    if (!initialized_)
    {
      continue;  // the next plan is from scratch anyway
    }
    uint8_t& m = pending_mark_[static_cast<std::size_t>(p)];
    if (!(m & kPending))
    {
      m |= kPending;
      pending_.push_back(p);
    }
    if (config_.goal_vicinity_cells >= 0.0)
    {
      const double dx = c.x - goal_cell_.x, dy = c.y - goal_cell_.y;
      if (dx * dx + dy * dy <= r2)
      {
        pending_near_goal_ = true;
      }
    }
  }
}

// ------------------------------------------------------------------ D* Lite core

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
  if (half_[ua + static_cast<std::size_t>(kDx[dir])] < 0 ||
      half_[static_cast<std::size_t>(a + kDy[dir] * pw_)] < 0)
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
    const std::size_t uu = static_cast<std::size_t>(u);
    const Key knew = calculateKey(u);
    if (keyLess(top.key, knew))
    {
      heap_.update(u, knew);
      continue;
    }
    ++expansions_;
    work_ += 8;
    if (g_[uu] > rhs_[uu])
    {
      // Overconsistent: make consistent and relax the predecessors.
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
    else
    {
      // Underconsistent: raise g to infinity and recompute the dependent predecessors.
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
  }
  return true;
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
      if (m & kTouched)
      {
        continue;
      }
      m |= kTouched;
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

void DStarLite::extractPath(PlanResult& result) const
{
  result.path.clear();
  int cur = start_;
  int64_t total = 0;
  const std::size_t limit = static_cast<std::size_t>(pw_) * static_cast<std::size_t>(ph_);
  result.path.push_back(unpad(cur));
  while (cur != goal_)
  {
    int best = -1;
    int64_t best_val = kInf;
    int64_t best_edge = kInf;
    for (int d = 0; d < 8; ++d)
    {
      const int s = cur + offset_[d];
      const int64_t gs = g_[static_cast<std::size_t>(s)];
      if (gs >= kInf)
      {
        continue;
      }
      const int64_t c = edge(cur, d);
      if (c + gs < best_val)
      {
        best_val = c + gs;
        best_edge = c;
        best = s;
      }
    }
    if (best < 0 || result.path.size() > limit)
    {
      result.path.clear();
      result.status = PlanStatus::NO_PATH;
      result.message = "path extraction failed (inconsistent search state)";
      return;
    }
    total += best_edge;
    cur = best;
    result.path.push_back(unpad(cur));
  }
  result.cost_units = total;
  result.cost = static_cast<double>(total) * grid_.resolution / GridCostModel::kStraight;
  result.status = PlanStatus::OK;
}

// ------------------------------------------------------------------ public API

Status DStarLite::setGoal(const Cell& goal)
{
  if (!has_map_)
  {
    return Status{PlanStatus::NO_MAP, "setGoal before setMap"};
  }
  if (!grid_.inside(goal))
  {
    return Status{PlanStatus::GOAL_OUT_OF_MAP, "goal outside the map"};
  }
  if (!has_goal_ || goal != goal_cell_)
  {
    initialized_ = false;
    scratch_reason_ = has_goal_ ? "new goal" : "first plan";
  }
  goal_cell_ = goal;
  has_goal_ = true;
  return Status{};
}

Status DStarLite::setStart(const Cell& start)
{
  if (!has_map_)
  {
    return Status{PlanStatus::NO_MAP, "setStart before setMap"};
  }
  if (!grid_.inside(start))
  {
    return Status{PlanStatus::START_OUT_OF_MAP, "start outside the map"};
  }
  start_cell_ = start;
  has_start_ = true;
  return Status{};
}

PlanResult DStarLite::replan()
{
  if (!has_goal_ || !has_start_)
  {
    PlanResult r;
    r.status = has_map_ ? PlanStatus::INVALID_INPUT : PlanStatus::NO_MAP;
    r.message = has_map_ ? "replan needs setStart and setGoal first" : "no map set";
    return r;
  }
  return plan(start_cell_, goal_cell_);
}

PlanResult DStarLite::expansionLimitReached()
{
  PlanResult result;
  result.status = PlanStatus::NO_PATH;
  result.message = "no path found within max_expansions";
  result.expansions = expansions_;
  last_work_ = work_;
  initialized_ = false;
  return result;
}

PlanResult DStarLite::doPlan(const Cell& start, const Cell& goal)
{
  PlanResult result;
  if (!has_goal_ || goal != goal_cell_)
  {
    initialized_ = false;
    scratch_reason_ = has_goal_ ? "new goal" : "first plan";
  }
  if (!initialized_ && scratch_reason_.empty())
  {
    scratch_reason_ = "config/map reset";
  }
  goal_cell_ = goal;
  start_cell_ = start;
  has_goal_ = has_start_ = true;
  if (static_cast<int>(half_.size()) != (grid_.width + 2) * (grid_.height + 2))
  {
    buildTables();
  }
  goal_ = pad(goal);
  start_ = pad(start);
  work_ = 0;
  expansions_ = 0;

  bool repaired = false;
  if (initialized_)
  {
    if (start_ != last_start_)
    {
      km_ += h(last_start_, start_);
      last_start_ = start_;
    }
    const double n = static_cast<double>(grid_.size());
    if (static_cast<double>(pending_.size()) > config_.replan_fraction * n)
    {
      scratch_reason_ = "many changes";
    }
    else if (pending_near_goal_)
    {
      scratch_reason_ = "change near goal";
    }
    else
    {
      const std::size_t budget = static_cast<std::size_t>(
          config_.repair_budget_fraction * static_cast<double>(std::max<std::size_t>(scratch_work_, 64)));
      if (applyPendingChanges(budget) && computeShortestPath(budget))
      {
        repaired = true;
      }
      else if (config_.max_expansions != 0 && expansions_ >= config_.max_expansions)
      {
        return expansionLimitReached();
      }
      else
      {
        scratch_reason_ = "repair budget exceeded";
      }
    }
  }
  if (!repaired)
  {
    initSearch();
    const bool done = computeShortestPath(std::numeric_limits<std::size_t>::max());
    scratch_work_ = work_;
    if (!done)
    {
      return expansionLimitReached();
    }
  }
  else
  {
    scratch_reason_.clear();
  }
  last_from_scratch_ = !repaired;
  last_work_ = work_;
  result.expansions = expansions_;
  result.repaired = repaired;
  if (rhs_[static_cast<std::size_t>(start_)] >= kInf)
  {
    result.status = PlanStatus::NO_PATH;
    result.message = "goal unreachable from start";
    return result;
  }
  extractPath(result);
  return result;
}

}  // namespace e2map
