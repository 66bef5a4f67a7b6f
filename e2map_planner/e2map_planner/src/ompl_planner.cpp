// OMPL-based planner on the cost grid (RRT*, Informed RRT*, PRM*) with a cost-map objective.
#include "e2map_planner/ompl_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace e2map
{
namespace
{
constexpr double kInf = std::numeric_limits<double>::infinity();

// Geometry shared by the validity checker, motion validator and objective.
struct GridView
{
  const CostGrid* grid;
  std::vector<double> factor;  // 1 + f(c), negative = impassable

  bool passable(int x, int y) const
  {
    return grid->inside(x, y) && factor[static_cast<std::size_t>(grid->index(x, y))] >= 0.0;
  }
  double factorAt(int x, int y) const { return factor[static_cast<std::size_t>(grid->index(x, y))]; }
  // World (m) to continuous cell coordinates.
  double u(double wx) const { return (wx - grid->origin_x) / grid->resolution; }
  double v(double wy) const { return (wy - grid->origin_y) / grid->resolution; }
};

// Exact traversal (Amanatides & Woo 1987) of the segment (x0, y0) -> (x1, y1) in cell units.
// visit(cx, cy, t0, t1) is called for every cell the segment touches, with the parameter
// interval inside it; at an exact corner crossing both side cells are visited with t0 == t1.
// Stops early (returning false) when visit returns false.
template <class Visit>
bool traverse(double x0, double y0, double x1, double y1, Visit&& visit)
{
  int cx = static_cast<int>(std::floor(x0));
  int cy = static_cast<int>(std::floor(y0));
  const int ex = static_cast<int>(std::floor(x1));
  const int ey = static_cast<int>(std::floor(y1));
  const double dx = x1 - x0, dy = y1 - y0;
  const int sx = dx > 0 ? 1 : (dx < 0 ? -1 : 0);
  const int sy = dy > 0 ? 1 : (dy < 0 ? -1 : 0);
  double tmx = sx > 0 ? (cx + 1 - x0) / dx : (sx < 0 ? (x0 - cx) / -dx : kInf);
  double tmy = sy > 0 ? (cy + 1 - y0) / dy : (sy < 0 ? (y0 - cy) / -dy : kInf);
  const double tdx = sx != 0 ? 1.0 / std::fabs(dx) : kInf;
  const double tdy = sy != 0 ? 1.0 / std::fabs(dy) : kInf;
  double t = 0.0;
  const int max_steps = std::abs(ex - cx) + std::abs(ey - cy) + 4;
  for (int step = 0; step <= max_steps; ++step)
  {
    const double tn = std::min(1.0, std::min(tmx, tmy));
    if (!visit(cx, cy, t, tn))
    {
      return false;
    }
    if (tn >= 1.0 || (cx == ex && cy == ey))
    {
      return true;
    }
    if (tmx < tmy)
    {
      cx += sx;
      t = tmx;
      tmx += tdx;
    }
    else if (tmy < tmx)
    {
      cy += sy;
      t = tmy;
      tmy += tdy;
    }
    else
    {  // exact corner: touch both side cells, then move diagonally
      if (!visit(cx + sx, cy, tmx, tmx) || !visit(cx, cy + sy, tmx, tmx))
      {
        return false;
      }
      cx += sx;
      cy += sy;
      t = tmx;
      tmx += tdx;
      tmy += tdy;
    }
  }
  return true;
}

class GridMotionValidator : public ob::MotionValidator
{
public:
  GridMotionValidator(const ob::SpaceInformationPtr& si, const GridView& view)
    : ob::MotionValidator(si), view_(view)
  {
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override
  {
    const bool ok = check(s1, s2, nullptr);
    ok ? valid_++ : invalid_++;
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override
  {
    double t_bad = 1.0;
    const bool ok = check(s1, s2, &t_bad);
    if (!ok)
    {
      // Last valid point: just before the first blocked cell.
      last_valid.second = std::max(0.0, t_bad - 1e-6);
      if (last_valid.first != nullptr)
      {
        si_->getStateSpace()->interpolate(s1, s2, last_valid.second, last_valid.first);
      }
      invalid_++;
    }
    else
    {
      valid_++;
    }
    return ok;
  }

private:
  bool check(const ob::State* s1, const ob::State* s2, double* t_bad) const
  {
    const auto* a = s1->as<ob::RealVectorStateSpace::StateType>();
    const auto* b = s2->as<ob::RealVectorStateSpace::StateType>();
    return traverse(view_.u(a->values[0]), view_.v(a->values[1]), view_.u(b->values[0]),
                    view_.v(b->values[1]), [&](int cx, int cy, double t0, double) {
                      if (view_.passable(cx, cy))
                      {
                        return true;
                      }
                      if (t_bad != nullptr)
                      {
                        *t_bad = t0;
                      }
                      return false;
                    });
  }
  const GridView& view_;
};

// Line integral of (1 + f(c)) over the segment (m). Admissible heuristic: Euclidean length.
class GridCostObjective : public ob::PathLengthOptimizationObjective
{
public:
  GridCostObjective(const ob::SpaceInformationPtr& si, const GridView& view)
    : ob::PathLengthOptimizationObjective(si), view_(view)
  {
    description_ = "E2Map grid cost integral";
  }
  ob::Cost motionCost(const ob::State* s1, const ob::State* s2) const override
  {
    const auto* a = s1->as<ob::RealVectorStateSpace::StateType>();
    const auto* b = s2->as<ob::RealVectorStateSpace::StateType>();
    const double len = std::hypot(b->values[0] - a->values[0], b->values[1] - a->values[1]);
    double total = 0.0;
    traverse(view_.u(a->values[0]), view_.v(a->values[1]), view_.u(b->values[0]), view_.v(b->values[1]),
             [&](int cx, int cy, double t0, double t1) {
               if (t1 > t0)
               {
                 const double f = view_.passable(cx, cy) ? view_.factorAt(cx, cy) : kInf;
                 total += (t1 - t0) * len * f;
               }
               return true;
             });
    return ob::Cost(total);
  }

private:
  const GridView& view_;
};

bool diagonalNeighbours(const Cell& a, const Cell& b)
{
  return std::abs(a.x - b.x) == 1 && std::abs(a.y - b.y) == 1;
}

}  // namespace

std::string OmplPlannerConfig::validate() const
{
  std::ostringstream s;
  if (planner != "rrtstar" && planner != "informed_rrtstar" && planner != "prmstar")
  {
    s << "planner must be rrtstar, informed_rrtstar or prmstar, got '" << planner << "'";
  }
  else if (!std::isfinite(time_limit_s) || time_limit_s <= 0.0)
  {
    s << "time_limit_s must be finite and > 0, got " << time_limit_s;
  }
  else if (!std::isfinite(range_m) || range_m < 0.0)
  {
    s << "range_m must be finite and >= 0, got " << range_m;
  }
  else if (!std::isfinite(goal_bias) || goal_bias < 0.0 || goal_bias > 1.0)
  {
    s << "goal_bias must be in 0..1, got " << goal_bias;
  }
  return s.str();
}

Status OmplPlanner::setOmplConfig(const OmplPlannerConfig& config)
{
  const std::string err = config.validate();
  if (!err.empty())
  {
    return Status{PlanStatus::INVALID_INPUT, "invalid OMPL planner config: " + err};
  }
  if (config.seed != 0 && config.seed != ompl_config_.seed)
  {
    // OMPL: effective only before its first random generator; later calls only log an error.
    const ompl::msg::LogLevel level = ompl::msg::getLogLevel();
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(config.seed);
    ompl::msg::setLogLevel(level);
  }
  ompl_config_ = config;
  return Status{};
}

PlanResult OmplPlanner::doPlan(const Cell& start, const Cell& goal)
{
  PlanResult result;
  last_waypoints_.clear();
  last_continuous_cost_ = 0.0;
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);

  GridView view{&grid_, std::vector<double>(grid_.size())};
  for (std::size_t i = 0; i < view.factor.size(); ++i)
  {
    view.factor[i] = GridCostModel::cellFactor(grid_.costs[i], config_);
  }
  const GridCostModel model(grid_, config_);

  double sx, sy, gx, gy;
  grid_.cellToWorld(start, sx, sy);
  grid_.cellToWorld(goal, gx, gy);
  if (start == goal)
  {
    result.status = PlanStatus::OK;
    result.path = {start};
    result.cost = 0.0;
    last_waypoints_ = {{sx, sy}};
    return result;
  }

  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  const double eps = 1e-9 * grid_.resolution;
  bounds.setLow(0, grid_.origin_x);
  bounds.setHigh(0, grid_.origin_x + grid_.width * grid_.resolution - eps);
  bounds.setLow(1, grid_.origin_y);
  bounds.setHigh(1, grid_.origin_y + grid_.height * grid_.resolution - eps);
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&view](const ob::State* s) {
    const auto* st = s->as<ob::RealVectorStateSpace::StateType>();
    const double u = view.u(st->values[0]), v = view.v(st->values[1]);
    return std::isfinite(u) && std::isfinite(v) &&
           view.passable(static_cast<int>(std::floor(u)), static_cast<int>(std::floor(v)));
  });
  si->setMotionValidator(std::make_shared<GridMotionValidator>(si, view));
  si->setup();

  ob::ScopedState<ob::RealVectorStateSpace> s_state(space), g_state(space);
  s_state[0] = sx;
  s_state[1] = sy;
  g_state[0] = gx;
  g_state[1] = gy;
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(s_state, g_state, 0.25 * grid_.resolution);
  pdef->setOptimizationObjective(std::make_shared<GridCostObjective>(si, view));

  ob::PlannerPtr planner;
  if (ompl_config_.planner == "prmstar")
  {
    planner = std::make_shared<og::PRMstar>(si);
  }
  else if (ompl_config_.planner == "informed_rrtstar")
  {
    auto p = std::make_shared<og::InformedRRTstar>(si);
    p->setGoalBias(ompl_config_.goal_bias);
    if (ompl_config_.range_m > 0.0)
    {
      p->setRange(ompl_config_.range_m);
    }
    planner = p;
  }
  else
  {
    auto p = std::make_shared<og::RRTstar>(si);
    p->setGoalBias(ompl_config_.goal_bias);
    if (ompl_config_.range_m > 0.0)
    {
      p->setRange(ompl_config_.range_m);
    }
    planner = p;
  }
  planner->setProblemDefinition(pdef);
  planner->setup();
  const ob::PlannerStatus st = planner->solve(ompl_config_.time_limit_s);
  if (st != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution())
  {
    result.status = PlanStatus::NO_PATH;
    std::ostringstream s;
    s << "OMPL " << ompl_config_.planner << " found no exact solution within " << ompl_config_.time_limit_s
      << " s (" << st.asString() << ")";
    result.message = s.str();
    return result;
  }
  auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
  for (std::size_t i = 0; i < path->getStateCount(); ++i)
  {
    const auto* w = path->getState(i)->as<ob::RealVectorStateSpace::StateType>();
    last_waypoints_.emplace_back(w->values[0], w->values[1]);
  }
  // End exactly at the goal cell centre when the last waypoint is merely close to it.
  if (std::hypot(last_waypoints_.back().first - gx, last_waypoints_.back().second - gy) > 0.0)
  {
    last_waypoints_.emplace_back(gx, gy);
  }
  last_continuous_cost_ = 0.0;
  {
    ob::ScopedState<ob::RealVectorStateSpace> a(space), b(space);
    GridCostObjective obj(si, view);
    for (std::size_t i = 1; i < last_waypoints_.size(); ++i)
    {
      a[0] = last_waypoints_[i - 1].first;
      a[1] = last_waypoints_[i - 1].second;
      b[0] = last_waypoints_[i].first;
      b[1] = last_waypoints_[i].second;
      last_continuous_cost_ += obj.motionCost(a.get(), b.get()).value();
    }
  }

  // Cell chain: 4-connected traversal of each segment (a corner crossing goes through a side
  // cell), loops removed, then diagonal shortcuts where allowed and cheaper.
  std::vector<Cell> chain;
  std::vector<int> pos(grid_.size(), -1);
  bool blocked = false;
  auto push = [&](int cx, int cy) {
    const Cell c{cx, cy};
    if (!chain.empty() && chain.back() == c)
    {
      return;
    }
    if (!view.passable(cx, cy))
    {
      blocked = true;
      return;
    }
    const int i = grid_.index(c);
    if (pos[static_cast<std::size_t>(i)] >= 0)
    {  // loop: cut back to the first visit
      const std::size_t keep = static_cast<std::size_t>(pos[static_cast<std::size_t>(i)]) + 1;
      for (std::size_t k = keep; k < chain.size(); ++k)
      {
        pos[static_cast<std::size_t>(grid_.index(chain[k]))] = -1;
      }
      chain.resize(keep);
      return;
    }
    pos[static_cast<std::size_t>(i)] = static_cast<int>(chain.size());
    chain.push_back(c);
  };
  for (std::size_t i = 1; i < last_waypoints_.size() && !blocked; ++i)
  {
    const double x0 = view.u(last_waypoints_[i - 1].first), y0 = view.v(last_waypoints_[i - 1].second);
    const double x1 = view.u(last_waypoints_[i].first), y1 = view.v(last_waypoints_[i].second);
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
        if (view.passable(c.x, prev.y))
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
      return !blocked;
    });
  }
  if (blocked || chain.empty() || chain.front() != start || chain.back() != goal)
  {
    result.status = PlanStatus::NO_PATH;
    result.message = "OMPL path could not be converted into a collision-free cell path";
    return result;
  }
  std::vector<Cell> out;
  out.reserve(chain.size());
  for (const Cell& c : chain)
  {
    if (out.size() >= 2 && diagonalNeighbours(out[out.size() - 2], c))
    {
      const int a = grid_.index(out[out.size() - 2]);
      const int m = grid_.index(out.back());
      const int b = grid_.index(c);
      if (model.edgeCost(a, b) < model.edgeCost(a, m) + model.edgeCost(m, b))
      {
        out.back() = c;
        continue;
      }
    }
    out.push_back(c);
  }
  result.path = out;
  result.cost_units = model.pathUnits(out);
  result.cost = model.toMetres(result.cost_units);
  if (result.cost_units >= GridCostModel::kInfinite)
  {
    result.path.clear();
    result.status = PlanStatus::NO_PATH;
    result.message = "OMPL path converted into an invalid cell path";
    return result;
  }
  result.status = PlanStatus::OK;
  return result;
}

}  // namespace e2map
