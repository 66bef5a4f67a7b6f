#include "e2map_planner/mppi/critic.hpp"

#include <cmath>
#include <limits>

namespace e2map
{
namespace mppi
{

double distanceToGoal(const CriticData& data)
{
  return std::hypot(data.state.pose.x - data.goal.x, data.state.pose.y - data.goal.y);
}

int furthestReachedPathPoint(const CriticData& data)
{
  if (data.furthest_reached_path_point >= 0)
  {
    return data.furthest_reached_path_point;
  }
  const int n = data.path.size();
  const Eigen::Index time = data.trajectories.x.cols();
  if (n == 0 || time == 0)
  {
    return -1;
  }
  const auto last_x = data.trajectories.x.col(time - 1);
  const auto last_y = data.trajectories.y.col(time - 1);
  const Eigen::Index batch = last_x.rows();
  Eigen::ArrayXf best = Eigen::ArrayXf::Constant(batch, std::numeric_limits<float>::infinity());
  Eigen::ArrayXi index = Eigen::ArrayXi::Zero(batch);
  for (int j = 0; j < n; ++j)
  {
    const Eigen::ArrayXf d = (last_x - data.path.x(j)).square() + (last_y - data.path.y(j)).square();
    index = (d < best).select(j, index);
    best = best.min(d);
  }
  data.furthest_reached_path_point = index.maxCoeff();
  return data.furthest_reached_path_point;
}

bool Critic::configure(const std::string& name, const CriticParams& overrides, std::string* error)
{
  CriticParams candidate = params_;
  for (const auto& kv : overrides)
  {
    auto it = candidate.find(kv.first);
    if (it == candidate.end())
    {
      if (error)
        *error = type() + " '" + name + "': unknown parameter '" + kv.first + "'";
      return false;
    }
    if (!std::isfinite(kv.second))
    {
      if (error)
        *error = type() + " '" + name + "': parameter '" + kv.first + "' is not finite";
      return false;
    }
    it->second = kv.second;
  }
  std::string why;
  if (!validate(candidate, &why))
  {
    if (error)
      *error = type() + " '" + name + "': " + why;
    return false;
  }
  name_ = name.empty() ? type() : name;
  params_ = candidate;
  onConfigure();
  return true;
}

bool Critic::validate(const CriticParams& candidate, std::string* error) const
{
  for (const auto& kv : candidate)
  {
    const bool nonneg = kv.first == "weight" || kv.first == "threshold_to_consider" ||
                        kv.first == "offset_from_furthest" || kv.first == "collision_cost" ||
                        kv.first == "max_path_occupancy_ratio";
    if (nonneg && kv.second < 0.0)
    {
      *error = "parameter '" + kv.first + "' must be >= 0";
      return false;
    }
    if ((kv.first == "power" || kv.first == "trajectory_point_step") && kv.second <= 0.0)
    {
      *error = "parameter '" + kv.first + "' must be > 0";
      return false;
    }
  }
  return true;
}

}  // namespace mppi
}  // namespace e2map
