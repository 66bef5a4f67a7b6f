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
}  // namespace

bool CostGrid::worldToCell(double wx, double wy, Cell& c) const
{
  if (!std::isfinite(wx) || !std::isfinite(wy) || !(resolution > 0.0))
  {
    return false;
  }
  const double fx = std::floor((wx - origin_x) / resolution);
  const double fy = std::floor((wy - origin_y) / resolution);
  if (fx < 0.0 || fy < 0.0 || fx >= width || fy >= height)
  {
    return false;
  }
  c.x = static_cast<int>(fx);
  c.y = static_cast<int>(fy);
  return true;
}

void CostGrid::cellToWorld(const Cell& c, double& wx, double& wy) const
{
  wx = origin_x + (c.x + 0.5) * resolution;
  wy = origin_y + (c.y + 0.5) * resolution;
}

std::string CostGrid::validate() const
{
  std::ostringstream s;
  if (width <= 0 || height <= 0)
  {
    s << "grid size must be positive, got " << width << " x " << height;
  }
  else if (static_cast<long long>(width) * height > (1LL << 30))
  {
    s << "grid too large: " << width << " x " << height;
  }
  else if (!std::isfinite(resolution) || resolution <= 0.0)
  {
    s << "resolution must be finite and > 0, got " << resolution;
  }
  else if (!std::isfinite(origin_x) || !std::isfinite(origin_y))
  {
    s << "origin must be finite";
  }
  else if (costs.size() != size())
  {
    s << "costs has " << costs.size() << " values, expected width * height = " << size();
  }
  return s.str();
}

const char* toString(PlanStatus code)
{
  switch (code)
  {
    case PlanStatus::OK:
      return "OK";
    case PlanStatus::START_BLOCKED:
      return "START_BLOCKED";
    case PlanStatus::GOAL_BLOCKED:
      return "GOAL_BLOCKED";
    case PlanStatus::START_OUT_OF_MAP:
      return "START_OUT_OF_MAP";
    case PlanStatus::GOAL_OUT_OF_MAP:
      return "GOAL_OUT_OF_MAP";
    case PlanStatus::NO_PATH:
      return "NO_PATH";
    case PlanStatus::INVALID_INPUT:
      return "INVALID_INPUT";
    case PlanStatus::NO_MAP:
      return "NO_MAP";
  }
  return "UNKNOWN";
}

std::string PlannerConfig::validate() const
{
  std::ostringstream s;
  if (!std::isfinite(cost_weight) || cost_weight < 0.0 || cost_weight > 1000.0)
  {
    s << "cost_weight must be in 0..1000, got " << cost_weight;
  }
  else if (lethal_cost < 1 || lethal_cost > 255)
  {
    s << "lethal_cost must be in 1..255, got " << lethal_cost;
  }
  else if (unknown_cost < 0 || unknown_cost > 252)
  {
    s << "unknown_cost must be in 0..252, got " << unknown_cost;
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
  if (v == CostGrid::NO_INFORMATION)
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
  const int c = (v == CostGrid::NO_INFORMATION) ? config.unknown_cost : static_cast<int>(v);
  // Values 253/254 can only be passable with lethal_cost > 254; they weigh like 252.
  const int capped = c > CostGrid::MAX_NON_OBSTACLE ? CostGrid::MAX_NON_OBSTACLE : c;
  return 1.0 + config.cost_weight * static_cast<double>(capped) / 252.0;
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

GridCostModel::GridCostModel(const CostGrid& grid, const PlannerConfig& config)
  : width_(grid.width)
  , height_(grid.height)
  , resolution_(grid.resolution)
  , half_(grid.size())
  , half_diag_(grid.size())
{
  for (std::size_t i = 0; i < half_.size(); ++i)
  {
    half_[i] = halfEdgeUnits(grid.costs[i], config, false);
    half_diag_[i] = halfEdgeUnits(grid.costs[i], config, true);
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
  if (a < 0 || b < 0 || a >= width_ * height_ || b >= width_ * height_ || (dx == 0 && dy == 0) ||
      std::abs(dx) > 1 || std::abs(dy) > 1)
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

Status GridPlanner::setConfig(const PlannerConfig& config)
{
  const std::string err = config.validate();
  if (!err.empty())
  {
    return Status{PlanStatus::INVALID_INPUT, "invalid planner config: " + err};
  }
  config_ = config;
  onReset();
  return Status{};
}

Status GridPlanner::setMap(const CostGrid& grid)
{
  const std::string err = grid.validate();
  if (!err.empty())
  {
    return Status{PlanStatus::INVALID_INPUT, "invalid map: " + err};
  }
  grid_ = grid;
  has_map_ = true;
  onReset();
  return Status{};
}

Status GridPlanner::updateCells(const std::vector<CellUpdate>& changes)
{
  if (!has_map_)
  {
    return Status{PlanStatus::NO_MAP, "updateCells before setMap"};
  }
  const int n = static_cast<int>(grid_.size());
  for (const CellUpdate& u : changes)
  {
    if (u.index < 0 || u.index >= n)
    {
      std::ostringstream s;
      s << "cell index " << u.index << " outside the map (0.." << n - 1 << ")";
      return Status{PlanStatus::INVALID_INPUT, s.str()};
    }
  }
  std::vector<int> changed;
  changed.reserve(changes.size());
  for (const CellUpdate& u : changes)
  {
    uint8_t& v = grid_.costs[static_cast<std::size_t>(u.index)];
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
  return Status{};
}

Status GridPlanner::updateWindow(int x0, int y0, int w, int h, const std::vector<uint8_t>& data)
{
  if (!has_map_)
  {
    return Status{PlanStatus::NO_MAP, "updateWindow before setMap"};
  }
  if (w < 0 || h < 0 || x0 < 0 || y0 < 0 || x0 + w > grid_.width || y0 + h > grid_.height)
  {
    std::ostringstream s;
    s << "window " << w << " x " << h << " at (" << x0 << ", " << y0 << ") not inside the "
      << grid_.width << " x " << grid_.height << " map";
    return Status{PlanStatus::INVALID_INPUT, s.str()};
  }
  if (data.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h))
  {
    std::ostringstream s;
    s << "window data has " << data.size() << " values, expected " << w * h;
    return Status{PlanStatus::INVALID_INPUT, s.str()};
  }
  std::vector<int> changed;
  for (int y = 0; y < h; ++y)
  {
    for (int x = 0; x < w; ++x)
    {
      const int i = grid_.index(x0 + x, y0 + y);
      const uint8_t nv = data[static_cast<std::size_t>(y * w + x)];
      if (grid_.costs[static_cast<std::size_t>(i)] != nv)
      {
        grid_.costs[static_cast<std::size_t>(i)] = nv;
        changed.push_back(i);
      }
    }
  }
  if (!changed.empty())
  {
    onCellsChanged(changed);
  }
  return Status{};
}

Status GridPlanner::updateMap(const CostGrid& grid)
{
  const std::string err = grid.validate();
  if (!err.empty())
  {
    return Status{PlanStatus::INVALID_INPUT, "invalid map: " + err};
  }
  if (!has_map_ || grid.width != grid_.width || grid.height != grid_.height ||
      grid.resolution != grid_.resolution || grid.origin_x != grid_.origin_x ||
      grid.origin_y != grid_.origin_y)
  {
    return setMap(grid);
  }
  std::vector<int> changed;
  for (std::size_t i = 0; i < grid.costs.size(); ++i)
  {
    if (grid.costs[i] != grid_.costs[i])
    {
      grid_.costs[i] = grid.costs[i];
      changed.push_back(static_cast<int>(i));
    }
  }
  if (!changed.empty())
  {
    onCellsChanged(changed);
  }
  return Status{};
}

PlanResult GridPlanner::plan(const Cell& start, const Cell& goal)
{
  PlanResult r;
  if (!has_map_)
  {
    r.status = PlanStatus::NO_MAP;
    r.message = "no map set";
    return r;
  }
  if (!grid_.inside(start))
  {
    r.status = PlanStatus::START_OUT_OF_MAP;
    r.message = "start " + cellText(start) + " is outside the map";
    return r;
  }
  if (!grid_.inside(goal))
  {
    r.status = PlanStatus::GOAL_OUT_OF_MAP;
    r.message = "goal " + cellText(goal) + " is outside the map";
    return r;
  }
  const uint8_t sv = grid_.costs[static_cast<std::size_t>(grid_.index(start))];
  if (!GridCostModel::passableValue(sv, config_))
  {
    r.status = PlanStatus::START_BLOCKED;
    r.message = "start " + cellText(start) + " is blocked (cost " + std::to_string(sv) + ")";
    return r;
  }
  const uint8_t gv = grid_.costs[static_cast<std::size_t>(grid_.index(goal))];
  if (!GridCostModel::passableValue(gv, config_))
  {
    r.status = PlanStatus::GOAL_BLOCKED;
    r.message = "goal " + cellText(goal) + " is blocked (cost " + std::to_string(gv) + ")";
    return r;
  }
  return doPlan(start, goal);
}

}  // namespace e2map
