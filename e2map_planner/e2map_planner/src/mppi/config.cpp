#include "e2map_planner/mppi/config.hpp"

#include <cmath>
#include <sstream>

namespace e2map
{
namespace mppi
{

bool parseMotionModel(const std::string& text, MotionModel* model)
{
  if (text == "diff_drive")
  {
    *model = MotionModel::kDiffDrive;
    return true;
  }
  if (text == "omni")
  {
    *model = MotionModel::kOmni;
    return true;
  }
  return false;
}

MppiConfig MppiConfig::authorsPreset()
{
  MppiConfig config;
  config.batch_size = 2000;
  config.time_steps = 15;
  config.model_dt = 0.1;
  config.temperature = 3.0;
  config.controller_frequency = 10.0;
  return config;
}

namespace
{
bool fail(std::string* error, const std::string& message)
{
  if (error)
  {
    *error = message;
  }
  return false;
}
}  // namespace

bool MppiConfig::validate(std::string* error) const
{
  if (batch_size < 1)
    return fail(error, "batch_size must be >= 1");
  if (time_steps < 2)
    return fail(error, "time_steps must be >= 2");
  if (iteration_count < 1)
    return fail(error, "iteration_count must be >= 1");
  if (retry_attempt_limit < 0)
    return fail(error, "retry_attempt_limit must be >= 0");
  const std::pair<const char*, double> positive[] = {
      {"model_dt", model_dt},       {"controller_frequency", controller_frequency},
      {"temperature", temperature}, {"vx_std", vx_std},
      {"vy_std", vy_std},           {"wz_std", wz_std},
      {"ax_max", ax_max},           {"ay_max", ay_max},
      {"az_max", az_max},           {"prune_distance", prune_distance},
  };
  for (const auto& p : positive)
  {
    if (!std::isfinite(p.second) || p.second <= 0.0)
      return fail(error, std::string(p.first) + " must be finite and > 0");
  }
  const std::pair<const char*, double> nonnegative[] = {
      {"gamma", gamma}, {"vx_max", vx_max}, {"vy_max", vy_max}, {"wz_max", wz_max}};
  for (const auto& p : nonnegative)
  {
    if (!std::isfinite(p.second) || p.second < 0.0)
      return fail(error, std::string(p.first) + " must be finite and >= 0");
  }
  if (!std::isfinite(vx_min) || vx_min > vx_max)
    return fail(error, "vx_min must be finite and <= vx_max");
  MotionModel model;
  if (!parseMotionModel(motion_model, &model))
    return fail(error, "motion_model must be \"diff_drive\" or \"omni\", got \"" + motion_model + "\"");
  if (smoother_window > 1 && (smoother_window % 2 == 0 || smoother_window < 5))
    return fail(error, "smoother_window must be 0, 1 or an odd number >= 5");
  if (smoother_window < 0)
    return fail(error, "smoother_window must be >= 0");
  return true;
}

}  // namespace mppi
}  // namespace e2map
