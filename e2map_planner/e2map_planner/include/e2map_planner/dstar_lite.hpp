// D* Lite (Koenig & Likhachev, "D* Lite", AAAI 2002, optimised version of Fig. 4) on the
// 8-connected cost grid, ROS-free. Used as the E2Map global planner with emotion as cost
// (Kim et al. 2024, Sec. III-C: "D*" with emotion cost; we use the incremental D* Lite).
//
// The search runs from the goal towards the start, so the robot's motion (start changes) and
// cost changes are absorbed by repairing the previous search: km grows by h(last_start, start),
// and only the vertices whose outgoing edges changed are re-examined. Large changes (many
// cells, cells near the goal, or a repair that needs more work than a budget) fall back to a
// search from scratch so that no case is much slower than planning anew.
#pragma once

#include <cstdint>
#include <vector>

#include "e2map_planner/grid_planner.hpp"
#include "e2map_planner/indexed_heap.hpp"

namespace e2map
{
/// Incremental D* Lite planner. Edge cost: GridCostModel (same as AStar).
class DStarLite : public GridPlanner
{
public:
  DStarLite() = default;

  /// "dstar_lite".
  std::string name() const override { return "dstar_lite"; }

  /// Sets the goal. A different goal forgets the search (the next replan() is from scratch).
  /// kGoalOutOfMap / kNoMap on error (nothing changes). Passability is checked by replan().
  Result<PlanStatus> setGoal(const Cell& goal);
  /// Moves the start (the robot's current cell); keeps the search (km update on replan()).
  /// kStartOutOfMap / kNoMap on error (nothing changes).
  Result<PlanStatus> setStart(const Cell& start);
  /// Same as setStart: the robot moved to `start`.
  Result<PlanStatus> moveStart(const Cell& start) { return setStart(start); }
  /// Plans (or repairs) with the current start and goal; same checks as plan().
  PlanResult replan();

  /// True when the last successful plan was a search from scratch (not a repair).
  bool lastFromScratch() const { return last_from_scratch_; }
  /// Edge evaluations done by the last plan call (work measure used by the repair budget).
  std::size_t lastWork() const { return last_work_; }
  /// Cells changed since the last plan, waiting to be repaired.
  std::size_t pendingChanges() const { return pending_.size(); }
  /// Why the last plan went from scratch: "" (repaired), "first plan", "new goal",
  /// "many changes", "change near goal", "repair budget exceeded", "config/map reset".
  const std::string& lastScratchReason() const { return scratch_reason_; }

protected:
  void onReset() override;
  void onCellsChanged(const std::vector<int>& changed) override;
  PlanResult doPlan(const Cell& start, const Cell& goal) override;

private:
  using Key = HeapKey;
  // Direction order: 4 straight then 4 diagonal moves (dx, dy).
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  static constexpr uint8_t kPendingMark = 1;  // pending_mark_: cell is in pending_
  static constexpr uint8_t kTouchedMark = 2;  // pending_mark_: vertex rhs recomputed in this repair
  /// Outcome of an attempt to repair the previous search.
  enum class Repair
  {
    kRepaired,       ///< the search is consistent again
    kFromScratch,    ///< too many / too close changes or over budget: search anew
    kExpansionLimit  ///< max_expansions hit during the repair
  };

  void buildTables();
  void initSearch();  // fresh search for goal_ (g = rhs = inf)
  Key calculateKey(int v) const;
  int64_t h(int a, int b) const;       // octile heuristic between padded cells (units)
  int64_t edge(int a, int dir) const;  // cost of the edge a -> a + offset[dir] (units)
  void updateVertex(int v);
  int64_t bestRhs(int v) const;                                   // min over successors of c(v, s) + g(s)
  bool computeShortestPath(std::size_t work_budget);              // false: budget or expansion limit hit
  void expandOverconsistent(int u);                               // g(u) > rhs(u): g = rhs, relax predecessors
  void expandUnderconsistent(int u);                              // g(u) <= rhs(u): g = inf, recompute dependents
  void prepareGoalAndStart(const Cell& start, const Cell& goal);  // forget the search on a new goal
  Repair tryRepair();                                             // km update, then repair from the pending changes
  bool applyPendingChanges(std::size_t work_budget);              // false: budget exceeded
  void extractPath(PlanResult& result) const;
  PlanResult expansionLimitReached();  // kNoPath result; the next plan starts from scratch
  int pad(const Cell& c) const { return (c.y + 1) * pw_ + (c.x + 1); }
  Cell unpad(int p) const { return Cell{p % pw_ - 1, p / pw_ - 1}; }

  // Padded grid (one impassable border cell on each side: no bounds checks in the loops).
  int pw_{0};
  int ph_{0};
  int offset_[8]{};
  std::vector<int32_t> half_;       // F(c) of GridCostModel, negative = impassable (border too)
  std::vector<int32_t> half_diag_;  // FD(c)
  std::vector<int64_t> g_;
  std::vector<int64_t> rhs_;
  IndexedHeap heap_;  // over padded cell indices

  // Search state.
  bool initialized_{false};
  bool has_goal_{false};
  bool has_start_{false};
  Cell goal_cell_;
  Cell start_cell_;
  int goal_{-1};
  int start_{-1};
  int last_start_{-1};
  int64_t km_{0};
  std::size_t scratch_work_{0};  // edge evaluations of the last from-scratch search
  std::size_t work_{0};
  std::size_t expansions_{0};
  bool last_from_scratch_{false};
  std::size_t last_work_{0};
  std::string scratch_reason_;

  // Pending changed cells (padded indices), deduplicated with a stamp table.
  std::vector<int> pending_;
  std::vector<uint8_t> pending_mark_;
  bool pending_near_goal_{false};
};

}  // namespace e2map
