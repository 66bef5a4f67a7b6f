// Common ROS-free interface of the E2Map global grid planners (D* Lite, A*, OMPL).
//
// The planners work on the layered-costmap master grid itself, e2map::costmap::Costmap2D (the
// stack's one grid type: a GridGeometry plus uint8 costs), with the stack's one set of cost
// values (e2map_core/costmap/cost_values.hpp):
//   0 free, 1..252 cost, 253 inscribed, 254 lethal, 255 no information.
// Emotion enters as cost (Kim et al., "E2Map: Experience-and-Emotion Map for Self-Reflective
// Robot Navigation with Language Models", 2024, Sec. III-C): it is additive to the path length
// with a weight, see GridCostModel for the exact edge cost.
//
// Cells: (x, y) with (0, 0) at the map origin, linear index y * width + x (OccupancyGrid order).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "e2map_core/costmap/cost_values.hpp"
#include "e2map_core/costmap/costmap_2d.hpp"
#include "e2map_core/grid_geometry.hpp"
#include "e2map_core/result.hpp"

namespace e2map
{
/// A grid cell, (0, 0) at the map origin.
struct Cell
{
  int x{0};
  int y{0};
  bool operator==(const Cell& o) const { return x == o.x && y == o.y; }
  bool operator!=(const Cell& o) const { return !(*this == o); }
};

/// True when c is a cell of the grid.
inline bool inside(const GridGeometry& grid, const Cell& c)
{
  return grid.isInside(c.x, c.y);
}
/// Linear index y * width + x of c (no bounds check).
inline int cellIndex(const GridGeometry& grid, const Cell& c)
{
  return static_cast<int>(grid.index(c.x, c.y));
}
/// The cell of a linear index (no bounds check).
inline Cell cellOf(const GridGeometry& grid, int index)
{
  Cell c;
  grid.cellOf(static_cast<std::size_t>(index), c.x, c.y);
  return c;
}
/// World point (m) to cell; false (and c untouched) when outside the grid or not finite.
inline bool worldToCell(const GridGeometry& grid, double wx, double wy, Cell& c)
{
  return grid.worldToCell(wx, wy, c.x, c.y);
}
/// Centre of a cell in world coordinates (m).
inline void cellToWorld(const GridGeometry& grid, const Cell& c, double& wx, double& wy)
{
  grid.cellToWorld(c.x, c.y, wx, wy);
}

/// Outcome codes of the planners. Configuration and map calls return Result<PlanStatus> (a code
/// plus a message, empty on success), plan() a PlanResult (the same plus the path).
enum class PlanStatus
{
  kOk = 0,
  kStartBlocked,   ///< start cell impassable (cost >= lethal_cost, or unknown)
  kGoalBlocked,    ///< goal cell impassable
  kStartOutOfMap,  ///< start outside the grid
  kGoalOutOfMap,   ///< goal outside the grid
  kNoPath,         ///< goal unreachable from start (or planner found nothing in time)
  kInvalidInput,   ///< bad configuration, map or update (message says what)
  kNoMap           ///< plan() before a valid setMap()
};

/// snake_case name of a status code, e.g. "no_path".
const char* toString(PlanStatus code);

/// Parameters shared by all grid planners. Defaults in-class; units in the comments.
struct PlannerConfig
{
  /// Weight of the cell cost in the edge cost (dimensionless, 0..1000). With weight w, crossing
  /// cells of cost 252 costs (1 + w) times their length. 0 = shortest path ignoring cost.
  double cost_weight{1.0};
  /// Cells with cost >= lethal_cost are impassable (1..255). Default: inscribed (253) and above.
  int lethal_cost{costmap::kInscribedInflatedObstacle};
  /// When true, no-information (255) cells are passable with cost unknown_cost.
  bool allow_unknown{false};
  /// Cost given to unknown cells when allow_unknown (0..252).
  int unknown_cost{costmap::kFreeSpace};
  /// D* Lite: when more than this fraction of the map's cells changed since the last plan,
  /// replan from scratch instead of repairing (0..1).
  double replan_fraction{0.05};
  /// D* Lite: when a changed cell lies within this many cells (Euclidean) of the goal, replan
  /// from scratch (changes near the goal invalidate most of the search tree). < 0 disables.
  double goal_vicinity_cells{5.0};
  /// D* Lite: a repair that needs more than this fraction of the edge evaluations of the last
  /// from-scratch search is abandoned and the plan is made from scratch (> 0).
  double repair_budget_fraction{0.1};
  /// Upper bound on expanded cells per plan() call; 0 = unlimited. Exceeding it gives kNoPath.
  std::size_t max_expansions{0};

  /// Empty string when valid, else the reason.
  std::string validate() const;
};

/// One cell change for GridPlanner::updateCells: a linear index and its new cost.
struct CellUpdate
{
  int index{0};
  uint8_t cost{0};
};

/// Result of a plan() call: the outcome (code, message) plus the path. A default PlanResult is
/// a kNoPath failure.
struct PlanResult : Result<PlanStatus>
{
  PlanResult() : Result<PlanStatus>{PlanStatus::kNoPath, {}} {}
  std::vector<Cell> path;     ///< start ... goal (inclusive), 8-connected; empty on failure
  double cost{0.0};           ///< GridCostModel::pathCost of path (m, cost-weighted)
  int64_t cost_units{0};      ///< the same in exact integer cost units (GridCostModel)
  std::size_t expansions{0};  ///< cells expanded by the search in this call
  bool repaired{false};       ///< D* Lite: true when the previous search was repaired incrementally
};

/// The exact traversal cost used by every planner (documented in e2map_planner/README.md).
///
/// Costs are integers ("cost units", 1 unit = resolution / 10000 m of free travel), so that all
/// planners add them up exactly (D* Lite keys, A* and D* Lite compare bit for bit):
///   passable(c) = cost(c) < lethal_cost, and (cost(c) != 255 or allow_unknown)
///   f(c)        = cost_weight * min(cost'(c), 252) / 252,  cost'(c) = unknown_cost for 255
///                 (costmap::normalizedCost, the stack's one cost normalisation)
///   F(c)        = round(5000 * (1 + f(c))),   FD(c) = round(7071 * (1 + f(c)))
///   c(a, b)     = F(a) + F(b)     straight 8-neighbours   (= 10000 units per free cell)
///               = FD(a) + FD(b)   diagonal 8-neighbours   (= 14142 units, sqrt(2) to 1e-4)
///   c(a, b)     = infinite when a or b is impassable, or for a diagonal step when one of the
///                 two orthogonal cells it passes between is impassable (no corner cutting).
/// That is c(a, b) ~= resolution * |b - a| * (1 + (f(a) + f(b)) / 2) in metres.
/// Heuristic: 10000 * straight + 14142 * diagonal steps of the octile distance (consistent).
class GridCostModel
{
public:
  /// Cost units per cell of free straight travel.
  static constexpr int64_t kStraight = 10000;
  /// Cost units per cell of free diagonal travel (sqrt(2) rounded to 1e-4).
  static constexpr int64_t kDiagonal = 14142;
  /// Infinite cost (impassable edge).
  static constexpr int64_t kInfinite = INT64_MAX / 4;

  /// Builds the per-cell tables for grid and config (grid and config must be valid).
  GridCostModel(const costmap::Costmap2D& grid, const PlannerConfig& config);
  /// True when the cell with linear index i is passable.
  bool passable(int i) const { return half_[static_cast<std::size_t>(i)] >= 0; }
  /// True when the cell value v is passable under the config.
  static bool passableValue(uint8_t v, const PlannerConfig& config);
  /// 1 + f(c) for a passable value, -1 for an impassable one.
  static double cellFactor(uint8_t v, const PlannerConfig& config);
  /// F(c) (diagonal = false) or FD(c) (diagonal = true) of a cell value; -1 when impassable.
  static int32_t halfEdgeUnits(uint8_t v, const PlannerConfig& config, bool diagonal);
  /// Re-reads one cell value (after the grid changed at linear index i).
  void setCell(int i, uint8_t v, const PlannerConfig& config);
  /// Edge cost in units between two 8-neighbouring cells a, b (linear indices); kInfinite if
  /// blocked or not neighbours.
  int64_t edgeUnits(int a, int b) const;
  /// Edge cost in metres (edgeUnits * resolution / kStraight); infinity if blocked.
  double edgeCost(int a, int b) const;
  /// Sum of edge units of a path; kInfinite when a step is not an allowed move.
  int64_t pathUnits(const std::vector<Cell>& path) const;
  /// pathUnits in metres; infinity when a step is not an allowed move.
  double pathCost(const std::vector<Cell>& path) const;
  /// Octile heuristic in units, a consistent lower bound of the path cost.
  static int64_t heuristicUnits(int dx, int dy);
  /// Octile heuristic between two cells in metres.
  double heuristic(const Cell& a, const Cell& b) const;
  /// Units to metres for this grid.
  double toMetres(int64_t units) const;

private:
  int width_;
  int height_;
  double resolution_;
  std::vector<int32_t> half_;       // F(c), -1 impassable
  std::vector<int32_t> half_diag_;  // FD(c), -1 impassable
};

/// Abstract ROS-free grid planner. Owns a copy of the map; updates are fed incrementally.
/// Not thread-safe: call from one thread (or guard externally).
class GridPlanner
{
public:
  virtual ~GridPlanner() = default;

  /// Short planner name, e.g. "dstar_lite".
  virtual std::string name() const = 0;

  /// Sets the parameters; kInvalidInput (and nothing changes) when config.validate() fails.
  /// A valid change forgets any incremental search state.
  Result<PlanStatus> setConfig(const PlannerConfig& config);
  /// Current parameters.
  const PlannerConfig& config() const { return config_; }

  /// Replaces the whole map (copied); kInvalidInput (and nothing changes) when its geometry is
  /// invalid (GridGeometry::validate, e.g. an empty grid) or it has more than 2^30 cells.
  Result<PlanStatus> setMap(const costmap::Costmap2D& grid);
  /// True after a successful setMap().
  bool hasMap() const { return has_map_; }
  /// The planner's copy of the map.
  const costmap::Costmap2D& grid() const { return grid_; }

  /// Changes cell costs. Indices are linear (y * width + x). kInvalidInput (nothing changes)
  /// when an index is out of range or no map is set. Cells whose value does not change are
  /// ignored. D* Lite repairs its search from these cells on the next plan().
  Result<PlanStatus> updateCells(const std::vector<CellUpdate>& changes);
  /// Copies a w x h window (row-major, like map_msgs/OccupancyGridUpdate) at (x0, y0) into the
  /// map; the window must lie inside the map. Only cells whose value changes are fed back.
  Result<PlanStatus> updateWindow(int x0, int y0, int w, int h, const std::vector<uint8_t>& data);
  /// Compares grid with the current map: same geometry -> only changed cells are fed back
  /// (as updateCells); different geometry or no map yet -> setMap(grid).
  Result<PlanStatus> updateMap(const costmap::Costmap2D& grid);

  /// Plans from start to goal (cells). Checks in this order: map set, start / goal inside
  /// the map, start / goal passable; then searches. D* Lite reuses its previous search when
  /// the goal is unchanged (start moves update km; changed cells are repaired).
  PlanResult plan(const Cell& start, const Cell& goal);

protected:
  /// Called after a successful setMap() or setConfig(): drop any search state.
  virtual void onReset() = 0;
  /// Called after updateCells()/updateWindow()/updateMap() changed the listed cells (their
  /// new values are already in grid_). Default: nothing (non-incremental planners).
  virtual void onCellsChanged(const std::vector<int>& changed) { (void)changed; }
  /// Plans on grid_ with start/goal already checked (inside and passable).
  virtual PlanResult doPlan(const Cell& start, const Cell& goal) = 0;

  PlannerConfig config_;
  costmap::Costmap2D grid_;
  bool has_map_{false};
};

}  // namespace e2map
