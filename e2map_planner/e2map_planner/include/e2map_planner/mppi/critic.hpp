#pragma once
// Critic interface of the MPPI controller (Williams et al., ICRA 2017): each critic adds its
// cost for every sampled trajectory into one batch-sized cost array, in place (the shape of
// Nav2's mppi::critics::CriticFunction). Critics are plain classes with a default
// constructor so that they can also be loaded by pluginlib (base class e2map::mppi::Critic,
// see e2map_planner/mppi_critics.xml); the core itself never needs pluginlib.

#include <map>
#include <string>

#include <Eigen/Core>

#include "e2map_core/costmap/costmap_2d.hpp"

#include "e2map_planner/mppi/config.hpp"
#include "e2map_planner/mppi/types.hpp"

namespace e2map
{
namespace mppi
{

/// Named numeric critic parameters (booleans are 0/1). Each critic starts with its full set
/// of documented defaults; configure() can only override keys that exist.
using CriticParams = std::map<std::string, double>;

/// Everything a critic may read for one scoring pass. The arrays are batch x time.
/// `collision` and `furthest_reached_path_point` are outputs shared between critics.
struct CriticData
{
  const RobotState& state;            ///< current robot pose and velocity
  const Trajectories& trajectories;   ///< sampled poses (column t = pose after step t+1)
  const ControlArrays& velocities;    ///< applied velocities per sample and step
  const PathArrays& path;             ///< pruned local window of the path (may be empty)
  const Pose2D& goal;                 ///< last pose of the full path
  const costmap::Costmap2D* costmap;  ///< master cost grid snapshot, nullptr when none was set
  float model_dt;                     ///< s
  MotionModel motion_model;
  const MppiConfig& config;                          ///< the optimiser's configuration (velocity limits etc.)
  Eigen::Array<bool, Eigen::Dynamic, 1>& collision;  ///< per sample; critics set true on collision
  int& furthest_reached_path_point;                  ///< cache: -1 until a critic computes it
};

/// Distance from the robot's current position to the goal, m.
double distanceToGoal(const CriticData& data);

/// Index of the furthest path point that any sampled trajectory's last pose is closest to
/// (computed once per pass and cached in data.furthest_reached_path_point); -1 on an empty path.
int furthestReachedPathPoint(const CriticData& data);

/// Base class of all critics.
class Critic
{
public:
  virtual ~Critic() = default;

  /// Sets the instance name and overrides parameters. Unknown keys, non-finite values or
  /// values the critic rejects (see validate) leave the critic unchanged and return false
  /// with a message in `error`.
  bool configure(const std::string& name, const CriticParams& overrides, std::string* error = nullptr);

  /// Instance name (e.g. "goal"); type() until configure() gives one.
  std::string name() const { return name_.empty() ? type() : name_; }

  /// Class name without namespace, e.g. "GoalCritic" (the factory key).
  virtual std::string type() const = 0;

  /// Current parameter values (also the list of accepted keys with their defaults).
  const CriticParams& parameters() const { return params_; }

  /// Value of one parameter; throws std::out_of_range on an unknown key.
  double parameter(const std::string& key) const { return params_.at(key); }

  /// Adds this critic's cost of every sample into `costs` (size = batch), in place.
  virtual void score(const CriticData& data, Eigen::ArrayXf& costs) = 0;

protected:
  /// Derived classes pass their complete default parameter set.
  explicit Critic(CriticParams defaults) : params_(std::move(defaults)) {}

  /// Checks a candidate parameter set; returns false with a message to refuse it.
  virtual bool validate(const CriticParams& candidate, std::string* error) const;

  /// Called after a successful configure() so that derived classes can cache values.
  virtual void onConfigure() {}

  std::string name_;
  CriticParams params_;
};

}  // namespace mppi
}  // namespace e2map
