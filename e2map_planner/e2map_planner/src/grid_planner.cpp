// Common parts of the grid planners: grid helpers, cost model, input checks.
#include "e2map_planner/grid_planner.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

namespace e2map
{
namespace
{
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string cellText(const Cell& c)
{
  std::ostringstream s;
  s << "(" << c.x << ", " << c.y << ")";
  return s.str();
}

// "" when a map can be planned on, else the reason (index arithmetic is int: at most 2^30 cells).
std::string validateMap(const costmap::Costmap2D& grid)
{
  std::string err = grid.geometry().validate();
  if (err.empty() && grid.geometry().size() > (std::size_t{1} << 30))
  {
    std::ostringstream s;
    s << "grid too large: " << grid.sizeX() << " x " << grid.sizeY();
    err = s.str();
  }
  return err;
}

}  // namespace

const char* toString(PlanStatus code)
{
  switch (code)
  {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kStartBlocked:
      return "start_blocked";
    case PlanStatus::kGoalBlocked:
      return "goal_blocked";
    case PlanStatus::kStartOutOfMap:
      return "start_out_of_map";
    case PlanStatus::kGoalOutOfMap:
      return "goal_out_of_map";
    case PlanStatus::kNoPath:
      return "no_path";
    case PlanStatus::kInvalidInput:
      return "invalid_input";
    case PlanStatus::kNoMap:
      return "no_map";
  }
  return "unknown";
}

std::string PlannerConfig::validate() const
{
  std::ostringstream s;
  if (!std::isfinite(cost_weight) || cost_weight < 0.0 || cost_weight > 1000.0)
  {
    s << "cost_weight must be in 0..1000, got " << cost_weight;
  }
  else if (lethal_cost < 1 || lethal_cost > costmap::kNoInformation)
  {
    s << "lethal_cost must be in 1.." << int{costmap::kNoInformation} << ", got " << lethal_cost;
  }
  else if (unknown_cost < costmap::kFreeSpace || unknown_cost > costmap::kMaxNonObstacle)
  {
    s << "unknown_cost must be in 0.." << int{costmap::kMaxNonObstacle} << ", got " << unknown_cost;
  }
  else if (!std::isfinite(replan_fraction) || replan_fraction < 0.0 || replan_fraction > 1.0)
  {
    s << "replan_fraction must be in 0..1, got " << replan_fraction;
  }
  else if (std::isnan(goal_vicinity_cells))
  {
    s << "goal_vicinity_cells must not be NaN";
  }
  else if (!std::isfinite(repair_budget_fraction) || repair_budget_fraction <= 0.0)
  {
    s << "repair_budget_fraction must be finite and > 0, got " << repair_budget_fraction;
  }
  return s.str();
}

bool GridCostModel::passableValue(uint8_t v, const PlannerConfig& config)
{
  if (v == costmap::kNoInformation)
  {
    return config.allow_unknown;
  }
  return static_cast<int>(v) < config.lethal_cost;
}

double GridCostModel::cellFactor(uint8_t v, const PlannerConfig& config)
{
  if (!passableValue(v, config))
  {
    return -1.0;
  }
  const int c = (v == costmap::kNoInformation) ? config.unknown_cost : static_cast<int>(v);
  // Inscribed / lethal values can only be passable with lethal_cost above them; they weigh like
  // kMaxNonObstacle (normalizedCost caps them).
  return 1.0 + costmap::normalizedCost(static_cast<double>(c), config.cost_weight);
}

int32_t GridCostModel::halfEdgeUnits(uint8_t v, const PlannerConfig& config, bool diagonal)
{
  const double f = cellFactor(v, config);
  if (f < 0.0)
  {
    return -1;
  }
  return static_cast<int32_t>(std::llround((diagonal ? 7071.0 : 5000.0) * f));
}

GridCostModel::GridCostModel(const costmap::Costmap2D& grid, const PlannerConfig& config)
  : width_(grid.sizeX())
  , height_(grid.sizeY())
  , resolution_(grid.resolution())
  , half_(grid.cells().size())
  , half_diag_(grid.cells().size())
{
  const std::uint8_t* costs = grid.data();
  for (std::size_t i = 0; i < half_.size(); ++i)
  {
    half_[i] = halfEdgeUnits(costs[i], config, false);
    half_diag_[i] = halfEdgeUnits(costs[i], config, true);
  }
}

void GridCostModel::setCell(int i, uint8_t v, const PlannerConfig& config)
{
  half_[static_cast<std::size_t>(i)] = halfEdgeUnits(v, config, false);
  half_diag_[static_cast<std::size_t>(i)] = halfEdgeUnits(v, config, true);
}

int64_t GridCostModel::edgeUnits(int a, int b) const
{
  const int ax = a % width_, ay = a / width_;
  const int bx = b % width_, by = b / width_;
  const int dx = bx - ax, dy = by - ay;
  if (a < 0 || b < 0 || a >= width_ * height_ || b >= width_ * height_ || (dx == 0 && dy == 0) || std::abs(dx) > 1 ||
      std::abs(dy) > 1)
  {
    return kInfinite;
  }
  const std::size_t ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
  if (half_[ua] < 0 || half_[ub] < 0)
  {
    return kInfinite;
  }
  if (dx != 0 && dy != 0)
  {
    if (half_[static_cast<std::size_t>(ay * width_ + bx)] < 0 || half_[static_cast<std::size_t>(by * width_ + ax)] < 0)
    {
      return kInfinite;  // no corner cutting
    }
    return static_cast<int64_t>(half_diag_[ua]) + half_diag_[ub];
  }
  return static_cast<int64_t>(half_[ua]) + half_[ub];
}

double GridCostModel::toMetres(int64_t units) const
{
  return units >= kInfinite ? kInf : static_cast<double>(units) * resolution_ / static_cast<double>(kStraight);
}

double GridCostModel::edgeCost(int a, int b) const
{
  return toMetres(edgeUnits(a, b));
}

int64_t GridCostModel::pathUnits(const std::vector<Cell>& path) const
{
  int64_t total = 0;
  for (std::size_t i = 1; i < path.size(); ++i)
  {
    if (path[i - 1].x < 0 || path[i - 1].x >= width_ || path[i].x < 0 || path[i].x >= width_)
    {
      return kInfinite;
    }
    const int64_t e = edgeUnits(path[i - 1].y * width_ + path[i - 1].x, path[i].y * width_ + path[i].x);
    if (e >= kInfinite)
    {
      return kInfinite;
    }
    total += e;
  }
  return total;
}

double GridCostModel::pathCost(const std::vector<Cell>& path) const
{
  return toMetres(pathUnits(path));
}

int64_t GridCostModel::heuristicUnits(int dx, int dy)
{
  dx = std::abs(dx);
  dy = std::abs(dy);
  const int64_t mn = dx < dy ? dx : dy, mx = dx < dy ? dy : dx;
  return kStraight * (mx - mn) + kDiagonal * mn;
}

double GridCostModel::heuristic(const Cell& a, const Cell& b) const
{
  return toMetres(heuristicUnits(a.x - b.x, a.y - b.y));
}

// ---------------------------------------------------------------- GridPlanner

Result<PlanStatus> GridPlanner::setConfig(const PlannerConfig& config)
{
  const std::string err = config.validate();
  if (!err.empty())
  {
    return Result<PlanStatus>::failure(PlanStatus::kInvalidInput, "invalid planner config: " + err);
  }
  config_ = config;
  onReset();
  return Result<PlanStatus>::success();
}

Result<PlanStatus> GridPlanner::setMap(const costmap::Costmap2D& grid)
{
  const std::string err = validateMap(grid);
  if (!err.empty())
  {
    return Result<PlanStatus>::failure(PlanStatus::kInvalidInput, "invalid map: " + err);
  }
  grid_ = grid;
  has_map_ = true;
  onReset();
  return Result<PlanStatus>::success();
}

Result<PlanStatus> GridPlanner::updateCells(const std::vector<CellUpdate>& changes)
{
  if (!has_map_)
  {
    return Result<PlanStatus>::failure(PlanStatus::kNoMap, "updateCells before setMap");
  }
  const int n = static_cast<int>(grid_.cells().size());
  for (const CellUpdate& u : changes)
  {
    if (u.index < 0 || u.index >= n)
    {
      std::ostringstream s;
      s << "cell index " << u.index << " outside the map (0.." << n - 1 << ")";
      return Result<PlanStatus>::failure(PlanStatus::kInvalidInput, s.str());
    }
  }
  std::vector<int> changed;
  changed.reserve(changes.size());
  std::uint8_t* costs = grid_.data();
  for (const CellUpdate& u : changes)
  {
    uint8_t& v = costs[static_cast<std::size_t>(u.index)];
    if (v != u.cost)
    {
      v = u.cost;
      changed.push_back(u.index);
    }
  }
  if (!changed.empty())
  {
    onCellsChanged(changed);
  }
  return Result<PlanStatus>::success();
}

Result<PlanStatus> GridPlanner::updateWindow(int x0, int y0, int w, int h, const std::vector<uint8_t>& data)
{
  if (!has_map_)
  {
    return Result<PlanStatus>::failure(PlanStatus::kNoMap, "updateWindow before setMap");
  }
  if (w < 0 || h < 0 || x0 < 0 || y0 < 0 || x0 + w > grid_.sizeX() || y0 + h > grid_.sizeY())
  {
    std::ostringstream s;
    s << "window " << w << " x " << h << " at (" << x0 << ", " << y0 << ") not inside the " << grid_.sizeX() << " x "
      << grid_.sizeY() << " map";
    return Result<PlanStatus>::failure(PlanStatus::kInvalidInput, s.str());
  }
  if (data.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h))
  {
    std::ostringstream s;
    s << "window data has " << data.size() << " values, expected " << w * h;
    return Result<PlanStatus>::failure(PlanStatus::kInvalidInput, s.str());
  }
  std::vector<int> changed;
  for (int y = 0; y < h; ++y)
  {
    for (int x = 0; x < w; ++x)
    {
      const uint8_t nv = data[static_cast<std::size_t>(y * w + x)];
      if (grid_.cost(x0 + x, y0 + y) != nv)
      {
        grid_.setCost(x0 + x, y0 + y, nv);
        changed.push_back(static_cast<int>(grid_.index(x0 + x, y0 + y)));
      }
    }
  }
  if (!changed.empty())
  {
    onCellsChanged(changed);
  }
  return Result<PlanStatus>::success();
}

Result<PlanStatus> GridPlanner::updateMap(const costmap::Costmap2D& grid)
{
  const std::string err = validateMap(grid);
  if (!err.empty())
  {
    return Result<PlanStatus>::failure(PlanStatus::kInvalidInput, "invalid map: " + err);
  }
  if (!has_map_ || grid.geometry() != grid_.geometry())
  {
    return setMap(grid);
  }
  std::vector<int> changed;
  const std::uint8_t* source = grid.data();
  std::uint8_t* costs = grid_.data();
  for (std::size_t i = 0; i < grid.cells().size(); ++i)
  {
    if (source[i] != costs[i])
    {
      costs[i] = source[i];
      changed.push_back(static_cast<int>(i));
    }
  }
  if (!changed.empty())
  {
    onCellsChanged(changed);
  }
  return Result<PlanStatus>::success();
}

PlanResult GridPlanner::plan(const Cell& start, const Cell& goal)
{
  PlanResult r;
  const GridGeometry& g = grid_.geometry();
  if (!has_map_)
  {
    r.code = PlanStatus::kNoMap;
    r.message = "no map set";
    return r;
  }
  if (!inside(g, start))
  {
    r.code = PlanStatus::kStartOutOfMap;
    r.message = "start " + cellText(start) + " is outside the map";
    return r;
  }
  if (!inside(g, goal))
  {
    r.code = PlanStatus::kGoalOutOfMap;
    r.message = "goal " + cellText(goal) + " is outside the map";
    return r;
  }
  const uint8_t sv = grid_.cost(start.x, start.y);
  if (!GridCostModel::passableValue(sv, config_))
  {
    r.code = PlanStatus::kStartBlocked;
    r.message = "start " + cellText(start) + " is blocked (cost " + std::to_string(sv) + ")";
    return r;
  }
  const uint8_t gv = grid_.cost(goal.x, goal.y);
  if (!GridCostModel::passableValue(gv, config_))
  {
    r.code = PlanStatus::kGoalBlocked;
    r.message = "goal " + cellText(goal) + " is blocked (cost " + std::to_string(gv) + ")";
    return r;
  }
  return doPlan(start, goal);
}

}  // namespace e2map
