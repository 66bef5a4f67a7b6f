// D* Lite (Koenig & Likhachev 2002, optimised version) on the 8-connected cost grid: tables,
// change tracking, the plan/repair decision and path extraction (the search itself is in
// dstar_lite_search.cpp).
#include "e2map_planner/dstar_lite.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace e2map
{
namespace
{
constexpr int64_t kInf = GridCostModel::kInfinite;
}  // namespace

// ------------------------------------------------------------------ tables

void DStarLite::buildTables()
{
  pw_ = grid_.sizeX() + 2;
  ph_ = grid_.sizeY() + 2;
  const std::size_t n = static_cast<std::size_t>(pw_) * static_cast<std::size_t>(ph_);
  for (int d = 0; d < 8; ++d)
  {
    offset_[d] = kDy[d] * pw_ + kDx[d];
  }
  half_.assign(n, -1);
  half_diag_.assign(n, -1);
  for (int y = 0; y < grid_.sizeY(); ++y)
  {
    for (int x = 0; x < grid_.sizeX(); ++x)
    {
      const uint8_t v = grid_.cost(x, y);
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
    const Cell c = cellOf(grid_.geometry(), i);
    const int p = pad(c);
    const uint8_t v = grid_.data()[static_cast<std::size_t>(i)];
    half_[static_cast<std::size_t>(p)] = GridCostModel::halfEdgeUnits(v, config_, false);
    half_diag_[static_cast<std::size_t>(p)] = GridCostModel::halfEdgeUnits(v, config_, true);
    if (!initialized_)
    {
      continue;  // the next plan is from scratch anyway
    }
    uint8_t& m = pending_mark_[static_cast<std::size_t>(p)];
    if (!(m & kPendingMark))
    {
      m |= kPendingMark;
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
      result.code = PlanStatus::kNoPath;
      result.message = "path extraction failed (inconsistent search state)";
      return;
    }
    total += best_edge;
    cur = best;
    result.path.push_back(unpad(cur));
  }
  result.cost_units = total;
  result.cost = static_cast<double>(total) * grid_.resolution() / GridCostModel::kStraight;
  result.code = PlanStatus::kOk;
}

// ------------------------------------------------------------------ public API

Result<PlanStatus> DStarLite::setGoal(const Cell& goal)
{
  if (!has_map_)
  {
    return Result<PlanStatus>::failure(PlanStatus::kNoMap, "setGoal before setMap");
  }
  if (!inside(grid_.geometry(), goal))
  {
    return Result<PlanStatus>::failure(PlanStatus::kGoalOutOfMap, "goal outside the map");
  }
  if (!has_goal_ || goal != goal_cell_)
  {
    initialized_ = false;
    scratch_reason_ = has_goal_ ? "new goal" : "first plan";
  }
  goal_cell_ = goal;
  has_goal_ = true;
  return Result<PlanStatus>::success();
}

Result<PlanStatus> DStarLite::setStart(const Cell& start)
{
  if (!has_map_)
  {
    return Result<PlanStatus>::failure(PlanStatus::kNoMap, "setStart before setMap");
  }
  if (!inside(grid_.geometry(), start))
  {
    return Result<PlanStatus>::failure(PlanStatus::kStartOutOfMap, "start outside the map");
  }
  start_cell_ = start;
  has_start_ = true;
  return Result<PlanStatus>::success();
}

PlanResult DStarLite::replan()
{
  if (!has_goal_ || !has_start_)
  {
    PlanResult r;
    r.code = has_map_ ? PlanStatus::kInvalidInput : PlanStatus::kNoMap;
    r.message = has_map_ ? "replan needs setStart and setGoal first" : "no map set";
    return r;
  }
  return plan(start_cell_, goal_cell_);
}

PlanResult DStarLite::expansionLimitReached()
{
  PlanResult result;
  result.code = PlanStatus::kNoPath;
  result.message = "no path found within max_expansions";
  result.expansions = expansions_;
  last_work_ = work_;
  initialized_ = false;
  return result;
}

DStarLite::Repair DStarLite::tryRepair()
{
  if (start_ != last_start_)
  {
    km_ += h(last_start_, start_);
    last_start_ = start_;
  }
  const double n = static_cast<double>(grid_.cells().size());
  if (static_cast<double>(pending_.size()) > config_.replan_fraction * n)
  {
    scratch_reason_ = "many changes";
    return Repair::kFromScratch;
  }
  if (pending_near_goal_)
  {
    scratch_reason_ = "change near goal";
    return Repair::kFromScratch;
  }
  const std::size_t budget = static_cast<std::size_t>(config_.repair_budget_fraction *
                                                      static_cast<double>(std::max<std::size_t>(scratch_work_, 64)));
  if (applyPendingChanges(budget) && computeShortestPath(budget))
  {
    return Repair::kRepaired;
  }
  if (config_.max_expansions != 0 && expansions_ >= config_.max_expansions)
  {
    return Repair::kExpansionLimit;
  }
  scratch_reason_ = "repair budget exceeded";
  return Repair::kFromScratch;
}

void DStarLite::prepareGoalAndStart(const Cell& start, const Cell& goal)
{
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
  if (static_cast<int>(half_.size()) != (grid_.sizeX() + 2) * (grid_.sizeY() + 2))
  {
    buildTables();
  }
  goal_ = pad(goal);
  start_ = pad(start);
  work_ = 0;
  expansions_ = 0;
}

PlanResult DStarLite::doPlan(const Cell& start, const Cell& goal)
{
  prepareGoalAndStart(start, goal);
  const Repair repair = initialized_ ? tryRepair() : Repair::kFromScratch;
  if (repair == Repair::kExpansionLimit)
  {
    return expansionLimitReached();
  }
  const bool repaired = repair == Repair::kRepaired;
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
  PlanResult result;
  result.expansions = expansions_;
  result.repaired = repaired;
  if (rhs_[static_cast<std::size_t>(start_)] >= kInf)
  {
    result.code = PlanStatus::kNoPath;
    result.message = "goal unreachable from start";
    return result;
  }
  extractPath(result);
  return result;
}

}  // namespace e2map
