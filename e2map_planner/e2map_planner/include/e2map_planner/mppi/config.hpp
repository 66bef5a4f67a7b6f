#pragma once
// Configuration of the MPPI local controller (Williams et al., ICRA 2017; parameter names
// follow Nav2's MPPI controller where they mean the same thing).

#include <cstdint>
#include <string>

namespace e2map
{
namespace mppi
{

/// Motion models supported by the rollout.
enum class MotionModel
{
  kDiffDrive,  ///< vx and wz; vy is forced to zero
  kOmni        ///< vx, vy and wz
};

/// Parses "diff_drive" / "omni"; returns false (and leaves `model` untouched) otherwise.
bool parseMotionModel(const std::string& text, MotionModel* model);

/// All optimiser parameters with their defaults. Units: m, s, rad.
struct MppiConfig
{
  int batch_size = 2000;                    ///< number of sampled control sequences per iteration
  int time_steps = 56;                      ///< steps per sampled trajectory (horizon = time_steps * model_dt)
  double model_dt = 0.05;                   ///< integration step of the motion model, s
  double controller_frequency = 20.0;       ///< rate at which computeVelocity is called, Hz (warm start shift)
  int iteration_count = 1;                  ///< optimiser iterations per computeVelocity call
  double temperature = 3.0;                 ///< lambda: softmax temperature of the sample weights (cost units)
  double gamma = 0.15;                      ///< weight of the control cost term gamma * u^T Sigma^-1 eps
  double vx_std = 0.2;                      ///< std of the Gaussian noise on vx, m/s
  double vy_std = 0.2;                      ///< std of the Gaussian noise on vy, m/s (omni only)
  double wz_std = 0.4;                      ///< std of the Gaussian noise on wz, rad/s
  double vx_max = 0.5;                      ///< max forward velocity, m/s
  double vx_min = -0.35;                    ///< min forward velocity (negative = reverse allowed), m/s
  double vy_max = 0.5;                      ///< max |vy|, m/s (omni only)
  double wz_max = 1.9;                      ///< max |wz|, rad/s
  double ax_max = 3.0;                      ///< max |dvx/dt|, m/s^2
  double ay_max = 3.0;                      ///< max |dvy/dt|, m/s^2 (omni only)
  double az_max = 3.5;                      ///< max |dwz/dt|, rad/s^2
  std::string motion_model = "diff_drive";  ///< "diff_drive" or "omni"
  int smoother_window = 9;                  ///< Savitzky-Golay window (odd, >= 5), 0 or 1 disables smoothing
  bool shift_control_sequence = true;       ///< warm start: shift the sequence by the elapsed steps
  double prune_distance = 1.7;              ///< length of the path window handed to the critics, m
  int retry_attempt_limit = 1;              ///< resets and retries when every sample collides
  uint64_t seed = 0;                        ///< noise seed; 0 = seed from std::random_device on reset

  /// The settings of the E2Map authors (Kim et al. 2024): 2000 samples x 15 steps,
  /// dt 0.1 s, lambda 3 (= our default, the critic weights are scaled for it), called at
  /// 10 Hz; everything else as the defaults.
  static MppiConfig authorsPreset();

  /// Checks every field (positive sizes, finite values, ordered limits, known motion model,
  /// odd smoother window); on failure writes a message naming the field and returns false.
  bool validate(std::string* error = nullptr) const;
};

}  // namespace mppi
}  // namespace e2map
