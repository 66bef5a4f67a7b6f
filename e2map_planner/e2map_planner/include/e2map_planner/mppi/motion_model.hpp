#pragma once
// Vectorised rollouts for MPPI (Williams et al., ICRA 2017): velocity limits, acceleration
// limits and the kinematic diff-drive / omnidirectional models over batch x time arrays.

#include <vector>

#include <Eigen/Core>

#include "e2map_planner/mppi/config.hpp"
#include "e2map_planner/mppi/types.hpp"

namespace e2map
{
namespace mppi
{

/// Clamps the noised controls in place: to the velocity limits, then, step by step, to
/// |v_t - v_{t-1}| <= a_max * dt with v_{-1} = current (so the result is what the robot can
/// execute), then to the velocity limits again (they win when the measured velocity is
/// beyond them). For the diff-drive model vy is set to zero.
void applyControlLimits(const MppiConfig& config, MotionModel model, const Twist2D& current, ControlArrays& controls);

/// Integrates the body-frame velocities from `start`:
/// yaw_{t+1} = yaw_t + wz_t dt, x_{t+1} = x_t + (vx_t cos yaw_t - vy_t sin yaw_t) dt,
/// y_{t+1} = y_t + (vx_t sin yaw_t + vy_t cos yaw_t) dt. Resizes `out` to batch x time.
void rollout(const ControlArrays& controls, const Pose2D& start, float dt, Trajectories& out);

/// Savitzky-Golay smoothing (quadratic fit) of one control channel with an odd `window`.
/// The left edge is padded with `history` (previous applied values, oldest first; missing
/// ones repeat the first value), the right edge with the last value.
void savitzkyGolaySmooth(Eigen::ArrayXf& values, const std::vector<float>& history, int window);

/// The quadratic Savitzky-Golay smoothing coefficients for an odd window (sum = 1).
Eigen::ArrayXf savitzkyGolayCoefficients(int window);

}  // namespace mppi
}  // namespace e2map
