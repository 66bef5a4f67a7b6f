#pragma once
// The MPPI critics (Williams et al., ICRA 2017; set and names after Nav2's MPPI critics).
// Every critic has a `weight` and a `power`; the cost it adds for sample b is
// weight * (term_b)^power. The weights are ten times Nav2's so that the authors' temperature
// lambda = 3 is also our default (costs and lambda scale together). Formulas: e2map_planner/README.md. All critics are
// default-constructible so that pluginlib can create them.

#include <string>

#include "e2map_planner/mppi/critic.hpp"

namespace e2map
{
namespace mppi
{

/// Penalises velocities outside the limits of MppiConfig:
/// term = sum_t dt * (max(vx - vx_max, 0) + max(vx_min - vx, 0) + max(|vy| - vy_max, 0)
///                    + max(|wz| - wz_max, 0)).
/// Parameters: weight 40, power 1.
class ConstraintCritic : public Critic
{
public:
  ConstraintCritic();
  std::string type() const override { return "ConstraintCritic"; }
  void score(const CriticData& data, Eigen::ArrayXf& costs) override;
};

/// Cost of the cells the trajectory points fall in (emotion and obstacles of the master grid).
/// A point on a cell >= lethal_threshold (253 = inscribed, 254 lethal), or on unknown (255)
/// or off-grid when allow_unknown = 0, flags the sample as colliding and adds collision_cost
/// once. Otherwise term = mean_t normalizedCost(cost_t) (= min(cost_t, 252) / 252, the one
/// normalisation of e2map_core/costmap/cost_values.hpp), with unknown cells costing
/// normalizedCost(unknown_cost) when allow_unknown = 1. Does nothing when no grid is set.
/// Parameters: weight 100, power 1, collision_cost 1e6, lethal_threshold 253,
/// allow_unknown 0, unknown_cost 252, trajectory_point_step 1.
class CostMapCritic : public Critic
{
public:
  CostMapCritic();
  std::string type() const override { return "CostMapCritic"; }
  void score(const CriticData& data, Eigen::ArrayXf& costs) override;

protected:
  bool validate(const CriticParams& candidate, std::string* error) const override;

private:
  // costs += collision_cost for the samples that hit, weight * (sum / points)^power for the others.
  void addCosts(const CriticData& data, const Eigen::ArrayXf& sum, const Eigen::Array<bool, Eigen::Dynamic, 1>& hit,
                int points, Eigen::ArrayXf& costs) const;
};

/// Pulls the trajectories to the goal when the robot is within threshold_to_consider of it:
/// term = mean_t ||p_t - goal||.
/// Parameters: weight 50, power 1, threshold_to_consider 1.4 m.
class GoalCritic : public Critic
{
public:
  GoalCritic();
  std::string type() const override { return "GoalCritic"; }
  void score(const CriticData& data, Eigen::ArrayXf& costs) override;
};

/// Turns to the goal heading when the robot is within threshold_to_consider of the goal:
/// term = mean_t |wrap(yaw_t - goal.theta)|.
/// Parameters: weight 30, power 1, threshold_to_consider 0.5 m.
class GoalAngleCritic : public Critic
{
public:
  GoalAngleCritic();
  std::string type() const override { return "GoalAngleCritic"; }
  void score(const CriticData& data, Eigen::ArrayXf& costs) override;
};

/// Drives progress along the path while the robot is farther than threshold_to_consider from
/// the goal: term = ||p_T - path[min(f + offset_from_furthest, N - 1)]|| with f the furthest
/// reached path point (see furthestReachedPathPoint).
/// Parameters: weight 50, power 1, offset_from_furthest 6 (points), threshold_to_consider 1.4 m.
class PathFollowCritic : public Critic
{
public:
  PathFollowCritic();
  std::string type() const override { return "PathFollowCritic"; }
  void score(const CriticData& data, Eigen::ArrayXf& costs) override;
};

/// Keeps the trajectories close to the path while the robot is farther than
/// threshold_to_consider from the goal: term = mean over every trajectory_point_step-th point
/// (steps k*s - 1) of the distance to the nearest point of the local path window. Skipped when
/// more than max_path_occupancy_ratio of the window lies on inscribed/lethal cells (the path
/// is blocked: let the cost map critic steer around).
/// Parameters: weight 30, power 1, threshold_to_consider 0.5 m, trajectory_point_step 4,
/// max_path_occupancy_ratio 0.07.
class PathAlignCritic : public Critic
{
public:
  PathAlignCritic();
  std::string type() const override { return "PathAlignCritic"; }
  void score(const CriticData& data, Eigen::ArrayXf& costs) override;
};

/// Turns the robot towards the path first when it faces away from it: active while the robot is
/// farther than threshold_to_consider from the goal and the heading error from the robot to
/// the target point path[min(f + offset_from_furthest, N - 1)] exceeds max_angle_to_furthest;
/// then term = |wrap(atan2(target - p_T) - yaw_T)| of the last pose (with forward_preference
/// = 0 driving backwards counts too: min(a, pi - a)).
/// Parameters: weight 22, power 1, offset_from_furthest 4, threshold_to_consider 0.5 m,
/// max_angle_to_furthest 0.785 rad, forward_preference 1.
class PathAngleCritic : public Critic
{
public:
  PathAngleCritic();
  std::string type() const override { return "PathAngleCritic"; }
  void score(const CriticData& data, Eigen::ArrayXf& costs) override;
};

/// Penalises reversing while the robot is farther than threshold_to_consider from the goal:
/// term = sum_t dt * max(-vx_t, 0).
/// Parameters: weight 50, power 1, threshold_to_consider 0.5 m.
class PreferForwardCritic : public Critic
{
public:
  PreferForwardCritic();
  std::string type() const override { return "PreferForwardCritic"; }
  void score(const CriticData& data, Eigen::ArrayXf& costs) override;
};

}  // namespace mppi
}  // namespace e2map
