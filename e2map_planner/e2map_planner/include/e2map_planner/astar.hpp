// A* (Hart, Nilsson & Raphael 1968) on the 8-connected cost grid, ROS-free: the reference
// planner for D* Lite (same edge cost, GridCostModel) and a non-incremental global planner.
#pragma once

#include <cstdint>
#include <vector>

#include "e2map_planner/grid_planner.hpp"
#include "e2map_planner/indexed_heap.hpp"

namespace e2map
{
/// Forward A* from start to goal with the octile heuristic; every plan() is from scratch.
/// Ties on f are broken towards larger g (deeper nodes first).
class AStar : public GridPlanner
{
public:
  AStar() = default;
  /// "astar".
  std::string name() const override { return "astar"; }

protected:
  void onReset() override;
  void onCellsChanged(const std::vector<int>& changed) override;
  PlanResult doPlan(const Cell& start, const Cell& goal) override;

private:
  void buildTables();
  void allocateSearch();                                          // g, parent, stamps and heap sized for the grid
  void prepareSearch();                                           // new stamp, tables and arrays sized, empty open list
  void expand(int cv, const Cell& goal);                          // relax the 8 neighbours of the closed cell cv
  void relax(int nv, int parent, int64_t ng, int64_t heuristic);  // better g for nv: (re)open it
  std::vector<int32_t> half_;       // F(c) of GridCostModel per cell, negative = impassable
  std::vector<int32_t> half_diag_;  // FD(c)
  std::vector<int64_t> g_;
  std::vector<int> parent_;
  std::vector<uint32_t> seen_;    // search stamp per cell (no clearing between plans)
  std::vector<uint32_t> closed_;  // search stamp per cell
  uint32_t stamp_{0};
  IndexedHeap open_;  // key [f; -g], decrease-key on a better g
};

}  // namespace e2map
