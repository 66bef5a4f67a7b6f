#pragma once
// MPPI local controller (Williams et al., "Information Theoretic MPC for Model-Based
// Reinforcement Learning", ICRA 2017), as used by E2Map (Kim et al. 2024) to follow the
// D* Lite path over the emotion cost map. ROS-free: Eigen only.
//
// One computeVelocity call runs `iteration_count` times the loop of three steps
//   1. generateNoisedControls: u + eps, eps ~ N(0, diag(std^2)), clamped to the velocity
//      and acceleration limits; rolled out with the motion model (batch x time arrays);
//   2. evaluateTrajectories: critics add into one cost array, plus the control cost
//      gamma * sum_t u_t^T Sigma^-1 eps_t;
//   3. updateControlSequence: softmax weights exp(-(c - min c) / lambda), u = sum_b w_b v_b,
//      then Savitzky-Golay smoothing;
// then returns the first control and shifts the sequence for the next call (warm start).
// Not thread-safe: call from one thread (the ROS wrapper's control loop).

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "e2map_core/costmap/costmap_2d.hpp"
#include "e2map_core/result.hpp"

#include "e2map_planner/mppi/config.hpp"
#include "e2map_planner/mppi/critic.hpp"
#include "e2map_planner/mppi/noise.hpp"
#include "e2map_planner/mppi/types.hpp"

namespace e2map
{
namespace mppi
{

/// Outcome codes (kOk = 0), in the spirit of move_base_flex's outcome codes. Calls that change
/// controller inputs return Result<MppiCode>, computeVelocity an MppiResult.
enum class MppiCode
{
  kOk = 0,
  kInvalidConfig = 1,    ///< configure() got an invalid MppiConfig
  kInvalidState = 2,     ///< NaN/inf in the robot state
  kEmptyPath = 3,        ///< no path was set (or it was empty)
  kInvalidPath = 4,      ///< path with non-finite poses
  kInvalidCostGrid = 5,  ///< null or empty (invalid geometry) costmap
  kInvalidCritic = 6,    ///< unknown critic type or bad critic parameters
  kNoValidControl = 7    ///< every sampled trajectory collides, even after the retries
};

/// snake_case text for a code, e.g. "no_valid_control".
const char* toString(MppiCode code);

/// Result of one computeVelocity call: the outcome plus the command and diagnostics.
struct MppiResult : Result<MppiCode>
{
  Twist2D cmd;                             ///< velocity command (zero unless code == Success)
  std::vector<Pose2D> optimal_trajectory;  ///< rollout of the optimised sequence (time_steps poses)
  Trajectories sampled;                    ///< the last iteration's samples, only when asked
  Eigen::ArrayXf sample_costs;             ///< their total costs, only when asked
  double min_cost = 0.0;                   ///< lowest total sample cost of the last iteration
  int colliding_samples = 0;               ///< samples flagged as colliding in the last iteration
};

class MppiController
{
public:
  /// Creates a controller with `config` (the defaults if invalid, see configure) and the
  /// default critics (critic_factory.hpp: defaultCritics()).
  explicit MppiController(const MppiConfig& config = MppiConfig());

  /// Replaces the configuration and resets the optimiser; an invalid config is refused
  /// (kInvalidConfig, message names the field) and the old one kept.
  Result<MppiCode> configure(const MppiConfig& config);
  /// The configuration in use.
  const MppiConfig& config() const { return config_; }

  /// Replaces the critic list (scoring order = list order). Null entries are refused.
  /// Critics created by a pluginlib ClassLoader must not outlive it.
  Result<MppiCode> setCritics(std::vector<std::shared_ptr<Critic>> critics);
  /// The critics in scoring order.
  const std::vector<std::shared_ptr<Critic>>& critics() const { return critics_; }
  /// The critic with this instance name, nullptr if none.
  std::shared_ptr<Critic> critic(const std::string& name) const;

  /// Sets the path to follow (same frame as the state); its last pose is the goal. A path of
  /// one pose means "go to this pose". Empty or non-finite paths are refused, the old path kept.
  /// The next call looks for the robot along the whole path, later calls move forward from
  /// there (so the same full path may be set again every cycle).
  Result<MppiCode> setPath(const std::vector<Pose2D>& path);
  /// Forgets the path (computeVelocity then returns kEmptyPath).
  void clearPath();

  /// Sets the master cost grid: the costmap snapshot itself, shared and read in place (never
  /// copied; the snapshot must not change while it is set). A null or empty (invalid geometry)
  /// costmap is refused with kInvalidCostGrid and the old one kept.
  Result<MppiCode> setCostmap(std::shared_ptr<const costmap::Costmap2D> costmap);
  /// Forgets the grid: the cost map critic then adds nothing.
  void clearCostmap();

  /// Runs the optimiser from `state` and returns the command. With `return_samples` the
  /// result also carries the sampled trajectories and their costs (for markers).
  MppiResult computeVelocity(const RobotState& state, bool return_samples = false);

  /// Zeroes the control sequence and the smoother history, reseeds the noise (fixed seed:
  /// the same sequence of results again), and searches the whole path for the robot again.
  void reset();

  /// The current mean control sequence (after the last call's shift).
  const ControlSequence& controlSequence() const { return control_; }

private:
  void generateNoisedControls(const RobotState& state);
  void evaluateTrajectories(const RobotState& state);
  void updateControlSequence();
  void prunePath(const RobotState& state);
  void shiftControlSequence();
  void rolloutOptimal(const RobotState& state, std::vector<Pose2D>* out) const;
  Twist2D clampCommand(const Twist2D& cmd, const Twist2D& current) const;

  MppiConfig config_;
  MotionModel model_ = MotionModel::kDiffDrive;
  std::vector<std::shared_ptr<Critic>> critics_;
  std::vector<Pose2D> path_;
  int path_start_ = -1;  ///< path point closest to the robot (monotonic); -1 = search all
  PathArrays local_path_;
  std::shared_ptr<const costmap::Costmap2D> costmap_;  ///< the snapshot read by the critics, may be null

  GaussianNoise noise_;
  ControlSequence control_;
  Eigen::ArrayXXf eps_vx_, eps_vy_, eps_wz_;  ///< raw noise, batch x time
  ControlArrays velocities_;                  ///< applied (noised, clamped) controls
  Trajectories trajectories_;
  Eigen::ArrayXf costs_;
  Eigen::Array<bool, Eigen::Dynamic, 1> collision_;
  Eigen::ArrayXf weights_;
  std::vector<Twist2D> history_;  ///< last applied commands, oldest first
};

}  // namespace mppi
}  // namespace e2map
