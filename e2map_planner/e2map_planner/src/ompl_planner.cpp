// OMPL-based planner on the cost grid (RRT*, Informed RRT*, PRM*) with a cost-map objective
// (the grid traversal and the cell path conversion are in ompl_grid.hpp / ompl_grid.cpp).
#include "e2map_planner/ompl_planner.hpp"

#include "ompl_grid.hpp"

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
using ompl_grid::GridView;
using ompl_grid::noPath;
using ompl_grid::toCellPath;
using ompl_grid::traverse;
using ompl_grid::Waypoints;

constexpr double kInf = std::numeric_limits<double>::infinity();

class GridMotionValidator : public ob::MotionValidator
{
public:
  GridMotionValidator(const ob::SpaceInformationPtr& si, const GridView& view) : ob::MotionValidator(si), view_(view) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override
  {
    const bool ok = check(s1, s2, nullptr);
    ok ? valid_++ : invalid_++;
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override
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
    return traverse(view_.u(a->values[0]), view_.v(a->values[1]), view_.u(b->values[0]), view_.v(b->values[1]),
                    [&](int cx, int cy, double t0, double) {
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

// The OMPL problem on R^2 over the grid: bounds, validity, motion validator, objective.
struct OmplProblem
{
  std::shared_ptr<ob::RealVectorStateSpace> space;
  ob::SpaceInformationPtr si;
  ob::ProblemDefinitionPtr pdef;
};

// `view` must outlive the problem (the checkers hold a reference).
OmplProblem makeProblem(const GridView& view, double sx, double sy, double gx, double gy)
{
  const costmap::Costmap2D& grid = *view.grid;
  OmplProblem p;
  p.space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  const double eps = 1e-9 * grid.resolution();
  bounds.setLow(0, grid.originX());
  bounds.setHigh(0, grid.originX() + grid.sizeX() * grid.resolution() - eps);
  bounds.setLow(1, grid.originY());
  bounds.setHigh(1, grid.originY() + grid.sizeY() * grid.resolution() - eps);
  p.space->setBounds(bounds);
  p.si = std::make_shared<ob::SpaceInformation>(p.space);
  p.si->setStateValidityChecker([&view](const ob::State* s) {
    const auto* st = s->as<ob::RealVectorStateSpace::StateType>();
    const double u = view.u(st->values[0]), v = view.v(st->values[1]);
    return std::isfinite(u) && std::isfinite(v) &&
           view.passable(static_cast<int>(std::floor(u)), static_cast<int>(std::floor(v)));
  });
  p.si->setMotionValidator(std::make_shared<GridMotionValidator>(p.si, view));
  p.si->setup();

  ob::ScopedState<ob::RealVectorStateSpace> s_state(p.space), g_state(p.space);
  s_state[0] = sx;
  s_state[1] = sy;
  g_state[0] = gx;
  g_state[1] = gy;
  p.pdef = std::make_shared<ob::ProblemDefinition>(p.si);
  p.pdef->setStartAndGoalStates(s_state, g_state, 0.25 * grid.resolution());
  p.pdef->setOptimizationObjective(std::make_shared<GridCostObjective>(p.si, view));
  return p;
}

// The configured OMPL planner (RRT*, Informed RRT* or PRM*).
ob::PlannerPtr makePlanner(const OmplPlannerConfig& config, const ob::SpaceInformationPtr& si)
{
  if (config.planner == "prmstar")
  {
    return std::make_shared<og::PRMstar>(si);
  }
  std::shared_ptr<og::RRTstar> rrt;
  if (config.planner == "informed_rrtstar")
  {
    rrt = std::make_shared<og::InformedRRTstar>(si);
  }
  else
  {
    rrt = std::make_shared<og::RRTstar>(si);
  }
  rrt->setGoalBias(config.goal_bias);
  if (config.range_m > 0.0)
  {
    rrt->setRange(config.range_m);
  }
  return rrt;
}

// The solution's waypoints (world m), ending exactly at the goal cell centre.
Waypoints solutionWaypoints(const OmplProblem& p, double gx, double gy)
{
  Waypoints out;
  auto* path = p.pdef->getSolutionPath()->as<og::PathGeometric>();
  for (std::size_t i = 0; i < path->getStateCount(); ++i)
  {
    const auto* w = path->getState(i)->as<ob::RealVectorStateSpace::StateType>();
    out.emplace_back(w->values[0], w->values[1]);
  }
  if (std::hypot(out.back().first - gx, out.back().second - gy) > 0.0)
  {
    out.emplace_back(gx, gy);
  }
  return out;
}

// OMPL's objective (line integral of 1 + f(c), m) summed over the waypoints.
double continuousCost(const OmplProblem& p, const GridView& view, const Waypoints& waypoints)
{
  double total = 0.0;
  ob::ScopedState<ob::RealVectorStateSpace> a(p.space), b(p.space);
  GridCostObjective obj(p.si, view);
  for (std::size_t i = 1; i < waypoints.size(); ++i)
  {
    a[0] = waypoints[i - 1].first;
    a[1] = waypoints[i - 1].second;
    b[0] = waypoints[i].first;
    b[1] = waypoints[i].second;
    total += obj.motionCost(a.get(), b.get()).value();
  }
  return total;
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

Result<PlanStatus> OmplPlanner::setOmplConfig(const OmplPlannerConfig& config)
{
  const std::string err = config.validate();
  if (!err.empty())
  {
    return Result<PlanStatus>::failure(PlanStatus::kInvalidInput, "invalid OMPL planner config: " + err);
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
  return Result<PlanStatus>::success();
}

PlanResult OmplPlanner::doPlan(const Cell& start, const Cell& goal)
{
  last_waypoints_.clear();
  last_continuous_cost_ = 0.0;
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);

  GridView view{&grid_, std::vector<double>(grid_.cells().size())};
  for (std::size_t i = 0; i < view.factor.size(); ++i)
  {
    view.factor[i] = GridCostModel::cellFactor(grid_.data()[i], config_);
  }
  double sx, sy, gx, gy;
  cellToWorld(grid_.geometry(), start, sx, sy);
  cellToWorld(grid_.geometry(), goal, gx, gy);
  if (start == goal)
  {
    PlanResult result;
    result.code = PlanStatus::kOk;
    result.path = {start};
    result.cost = 0.0;
    last_waypoints_ = {{sx, sy}};
    return result;
  }

  const OmplProblem problem = makeProblem(view, sx, sy, gx, gy);
  const ob::PlannerPtr planner = makePlanner(ompl_config_, problem.si);
  planner->setProblemDefinition(problem.pdef);
  planner->setup();
  const ob::PlannerStatus st = planner->solve(ompl_config_.time_limit_s);
  if (st != ob::PlannerStatus::EXACT_SOLUTION || !problem.pdef->hasExactSolution())
  {
    std::ostringstream s;
    s << "OMPL " << ompl_config_.planner << " found no exact solution within " << ompl_config_.time_limit_s << " s ("
      << st.asString() << ")";
    return noPath(s.str());
  }
  last_waypoints_ = solutionWaypoints(problem, gx, gy);
  last_continuous_cost_ = continuousCost(problem, view, last_waypoints_);
  return toCellPath(view, last_waypoints_, config_, start, goal);
}

}  // namespace e2map
