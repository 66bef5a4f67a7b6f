// Sampling-based global planner on the cost grid with OMPL (Sucan, Moll & Kavraki 2012):
// RRT* (Karaman & Frazzoli 2011), Informed RRT* or PRM* on R^2 with a cost-map optimisation
// objective, for comparison with D* Lite. ROS-free (OMPL + the grid only).
//
// Validity: a state is valid when its cell is passable (GridCostModel). A motion is valid
// when every cell the straight segment touches (exact grid traversal, both cells at an
// exact corner crossing) is passable. Objective: the line integral of (1 + f(c)) over the
// segment (m). The returned cell path is the 4-connected traversal of the OMPL path with
// allowed diagonal shortcuts, and its cost is reported in the grid metric (GridCostModel::
// pathCost), so it is directly comparable with D* Lite and A* (never below the grid optimum).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "e2map_planner/grid_planner.hpp"

namespace e2map
{
/// Parameters of the OMPL planner (besides the shared PlannerConfig).
struct OmplPlannerConfig
{
  /// "rrtstar", "informed_rrtstar" or "prmstar".
  std::string planner{"rrtstar"};
  /// Planning time (s, > 0). RRT*/PRM* are anytime: they use all of it to improve the path.
  double time_limit_s{0.5};
  /// RRT*: steering range (m); 0 = OMPL's default (a fraction of the space extent).
  double range_m{0.0};
  /// RRT*: goal bias (0..1).
  double goal_bias{0.05};
  /// Seed for OMPL's (process-wide) random generator, applied once per process before the
  /// first plan; 0 = OMPL's own random seed.
  uint32_t seed{0};

  /// Empty string when valid, else the reason.
  std::string validate() const;
};

/// OMPL-based planner; the path it returns is a valid 8-connected cell path.
class OmplPlanner : public GridPlanner
{
public:
  OmplPlanner() = default;
  /// "ompl_<planner>", e.g. "ompl_rrtstar".
  std::string name() const override { return "ompl_" + ompl_config_.planner; }

  /// Sets the OMPL parameters; kInvalidInput (nothing changes) when invalid.
  Result<PlanStatus> setOmplConfig(const OmplPlannerConfig& config);
  /// Current OMPL parameters.
  const OmplPlannerConfig& omplConfig() const { return ompl_config_; }
  /// OMPL's own objective value of the last path (continuous line integral, m).
  double lastContinuousCost() const { return last_continuous_cost_; }
  /// Continuous waypoints (world m) of the last OMPL path, before conversion to cells.
  const std::vector<std::pair<double, double>>& lastWaypoints() const { return last_waypoints_; }

protected:
  void onReset() override {}
  PlanResult doPlan(const Cell& start, const Cell& goal) override;

private:
  OmplPlannerConfig ompl_config_;
  double last_continuous_cost_{0.0};
  std::vector<std::pair<double, double>> last_waypoints_;
};

}  // namespace e2map
