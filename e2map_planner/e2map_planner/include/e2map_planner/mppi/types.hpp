#pragma once
// Plain data types of the ROS-free MPPI controller core (Williams et al., "Information
// Theoretic MPC for Model-Based Reinforcement Learning", ICRA 2017).
// Everything is expressed in one planar frame chosen by the caller (e.g. "map" or "odom"):
// the robot pose, the path and the cost grid must all be in that frame. The cost grid is the
// layered costmap's snapshot itself (e2map::costmap::Costmap2D, cost values of
// e2map_core/costmap/cost_values.hpp), read in place.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace e2map
{
namespace mppi
{

/// Planar pose: position in metres, heading theta in radians (counter-clockwise from +x).
struct Pose2D
{
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

/// Planar body-frame velocity (like geometry_msgs/Twist restricted to the plane).
struct Twist2D
{
  double vx = 0.0;  ///< forward velocity, m/s
  double vy = 0.0;  ///< lateral velocity, m/s (always 0 for the diff-drive model)
  double wz = 0.0;  ///< yaw rate, rad/s
};

/// State handed to MppiController::computeVelocity.
struct RobotState
{
  Pose2D pose;       ///< pose in the controller frame
  Twist2D velocity;  ///< measured body-frame velocity (odometry twist)
};

/// Batch x time arrays of trajectory poses (column-major: one time step is one contiguous
/// column over all samples). Row b is sample b; column t is the pose after step t+1, i.e.
/// the robot's current pose is not included.
struct Trajectories
{
  Eigen::ArrayXXf x;
  Eigen::ArrayXXf y;
  Eigen::ArrayXXf yaw;

  /// Resizes all three arrays to batch x time (contents undefined).
  void resize(int batch, int time);
  /// Number of samples (rows).
  int batch() const { return static_cast<int>(x.rows()); }
  /// Number of time steps (columns).
  int time() const { return static_cast<int>(x.cols()); }
};

/// Batch x time arrays of body-frame velocities applied at each step (after noise,
/// velocity limits and acceleration limits). Column t drives the motion from pose t to t+1.
struct ControlArrays
{
  Eigen::ArrayXXf vx;
  Eigen::ArrayXXf vy;
  Eigen::ArrayXXf wz;

  /// Resizes all three arrays to batch x time (contents undefined).
  void resize(int batch, int time);
};

/// The mean control sequence being optimised: one value per time step.
struct ControlSequence
{
  Eigen::ArrayXf vx;
  Eigen::ArrayXf vy;
  Eigen::ArrayXf wz;

  /// Resizes to `time` steps and sets every value to zero.
  void reset(int time);
  /// Number of time steps.
  int time() const { return static_cast<int>(vx.size()); }
};

/// The local window of the global path handed to the critics (same frame as the robot).
struct PathArrays
{
  Eigen::ArrayXf x;
  Eigen::ArrayXf y;
  Eigen::ArrayXf yaw;
  /// Number of path points.
  int size() const { return static_cast<int>(x.size()); }
};

}  // namespace mppi
}  // namespace e2map
