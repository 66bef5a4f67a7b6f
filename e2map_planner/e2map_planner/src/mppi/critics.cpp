#include "e2map_planner/mppi/critics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace e2map
{
namespace mppi
{

namespace
{
// costs += weight * term^power (term >= 0).
template <typename Derived>
void addWeighted(Eigen::ArrayXf& costs, const Eigen::ArrayBase<Derived>& term, double weight, double power)
{
  const float w = static_cast<float>(weight);
  if (power == 1.0)
  {
    costs += w * term;
  }
  else
  {
    costs += w * term.pow(static_cast<float>(power));
  }
}
}  // namespace

// ---------------------------------------------------------------- ConstraintCritic
ConstraintCritic::ConstraintCritic() : Critic({{"weight", 40.0}, {"power", 1.0}})
{
}

void ConstraintCritic::score(const CriticData& data, Eigen::ArrayXf& costs)
{
  const MppiConfig& c = data.config;
  const auto& v = data.velocities;
  Eigen::ArrayXf term =
      ((v.vx - static_cast<float>(c.vx_max)).max(0.0f) + (static_cast<float>(c.vx_min) - v.vx).max(0.0f) +
       (v.wz.abs() - static_cast<float>(c.wz_max)).max(0.0f))
          .rowwise()
          .sum();
  if (v.vy.size() == v.vx.size())
  {
    term += (v.vy.abs() - static_cast<float>(c.vy_max)).max(0.0f).rowwise().sum();
  }
  term *= data.model_dt;
  addWeighted(costs, term, params_.at("weight"), params_.at("power"));
}

// ---------------------------------------------------------------- CostMapCritic
CostMapCritic::CostMapCritic()
  : Critic({{"weight", 100.0},
            {"power", 1.0},
            {"collision_cost", 1.0e6},
            {"lethal_threshold", static_cast<double>(costmap::kInscribedInflatedObstacle)},
            {"allow_unknown", 0.0},
            {"unknown_cost", static_cast<double>(costmap::kMaxNonObstacle)},
            {"trajectory_point_step", 1.0}})
{
}

bool CostMapCritic::validate(const CriticParams& candidate, std::string* error) const
{
  if (!Critic::validate(candidate, error))
    return false;
  const double thr = candidate.at("lethal_threshold");
  if (thr < 1.0 || thr > costmap::kNoInformation)
  {
    *error = "parameter 'lethal_threshold' must be in [1, 255]";
    return false;
  }
  const double unknown = candidate.at("unknown_cost");
  if (unknown < costmap::kFreeSpace || unknown > costmap::kMaxNonObstacle)
  {
    *error = "parameter 'unknown_cost' must be in [0, 252]";
    return false;
  }
  return true;
}

namespace
{
// Cell value -> normalised cost (costmap::normalizedCost), negative = collision.
struct CostTable
{
  float value[256];
};

CostTable makeCostTable(int lethal, bool allow_unknown, float unknown_cost)
{
  CostTable table;
  for (int v = 0; v < 256; ++v)
  {
    if (v == costmap::kNoInformation)
      table.value[v] = allow_unknown ? costmap::normalizedCost(unknown_cost) : -1.0f;
    else if (v >= lethal)
      table.value[v] = -1.0f;
    else
      table.value[v] = costmap::normalizedCost(static_cast<float>(v));
  }
  return table;
}
}  // namespace

void CostMapCritic::score(const CriticData& data, Eigen::ArrayXf& costs)
{
  const costmap::Costmap2D* grid = data.costmap;
  if (grid == nullptr || grid->cells().empty())
  {
    return;
  }
  const auto& xs = data.trajectories.x;
  const auto& ys = data.trajectories.y;
  const Eigen::Index batch = xs.rows();
  const Eigen::Index time = xs.cols();
  const int step = std::max(1, static_cast<int>(params_.at("trajectory_point_step")));
  const CostTable table =
      makeCostTable(static_cast<int>(params_.at("lethal_threshold")), params_.at("allow_unknown") != 0.0,
                    static_cast<float>(params_.at("unknown_cost")));
  const float outside = table.value[costmap::kNoInformation];
  const float inv_res = static_cast<float>(1.0 / grid->resolution());
  const float ox = static_cast<float>(grid->originX());
  const float oy = static_cast<float>(grid->originY());
  const int width = grid->sizeX();
  const int height = grid->sizeY();
  const uint8_t* cells = grid->data();

  Eigen::ArrayXf sum = Eigen::ArrayXf::Zero(batch);
  Eigen::Array<bool, Eigen::Dynamic, 1> hit = Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(batch, false);
  int points = 0;
  for (Eigen::Index t = step - 1; t < time; t += step)
  {
    ++points;
    const float* px = xs.col(t).data();
    const float* py = ys.col(t).data();
    for (Eigen::Index b = 0; b < batch; ++b)
    {
      const float fx = (px[b] - ox) * inv_res;
      const float fy = (py[b] - oy) * inv_res;
      float c = outside;
      if (fx >= 0.0f && fy >= 0.0f && fx < width && fy < height)
      {
        c = table.value[cells[static_cast<int>(fy) * width + static_cast<int>(fx)]];
      }
      if (c < 0.0f)
        hit(b) = true;
      else
        sum(b) += c;
    }
  }
  if (points > 0)
  {
    addCosts(data, sum, hit, points, costs);
  }
}

void CostMapCritic::addCosts(const CriticData& data, const Eigen::ArrayXf& sum,
                             const Eigen::Array<bool, Eigen::Dynamic, 1>& hit, int points, Eigen::ArrayXf& costs) const
{
  const float w = static_cast<float>(params_.at("weight"));
  const float power = static_cast<float>(params_.at("power"));
  const float collision_cost = static_cast<float>(params_.at("collision_cost"));
  const float inv_points = 1.0f / static_cast<float>(points);
  for (Eigen::Index b = 0; b < sum.size(); ++b)
  {
    if (hit(b))
    {
      costs(b) += collision_cost;
      data.collision(b) = true;
    }
    else
    {
      const float term = sum(b) * inv_points;
      costs(b) += w * (power == 1.0f ? term : std::pow(term, power));
    }
  }
}

// ---------------------------------------------------------------- GoalCritic
GoalCritic::GoalCritic() : Critic({{"weight", 50.0}, {"power", 1.0}, {"threshold_to_consider", 1.4}})
{
}

void GoalCritic::score(const CriticData& data, Eigen::ArrayXf& costs)
{
  if (distanceToGoal(data) > params_.at("threshold_to_consider"))
  {
    return;
  }
  const float gx = static_cast<float>(data.goal.x);
  const float gy = static_cast<float>(data.goal.y);
  const Eigen::ArrayXf term =
      ((data.trajectories.x - gx).square() + (data.trajectories.y - gy).square()).sqrt().rowwise().mean();
  addWeighted(costs, term, params_.at("weight"), params_.at("power"));
}

// ---------------------------------------------------------------- GoalAngleCritic
GoalAngleCritic::GoalAngleCritic() : Critic({{"weight", 30.0}, {"power", 1.0}, {"threshold_to_consider", 0.5}})
{
}

void GoalAngleCritic::score(const CriticData& data, Eigen::ArrayXf& costs)
{
  if (distanceToGoal(data) > params_.at("threshold_to_consider"))
  {
    return;
  }
  const float two_pi = static_cast<float>(2.0 * M_PI);
  const float pi = static_cast<float>(M_PI);
  const Eigen::ArrayXXf d = data.trajectories.yaw - static_cast<float>(data.goal.theta);
  // Wrap into [-pi, pi).
  const Eigen::ArrayXXf wrapped = d - two_pi * ((d + pi) / two_pi).floor();
  const Eigen::ArrayXf term = wrapped.abs().rowwise().mean();
  addWeighted(costs, term, params_.at("weight"), params_.at("power"));
}

// ---------------------------------------------------------------- PathFollowCritic
PathFollowCritic::PathFollowCritic()
  : Critic({{"weight", 50.0}, {"power", 1.0}, {"offset_from_furthest", 6.0}, {"threshold_to_consider", 1.4}})
{
}

void PathFollowCritic::score(const CriticData& data, Eigen::ArrayXf& costs)
{
  const int n = data.path.size();
  if (n == 0 || distanceToGoal(data) < params_.at("threshold_to_consider"))
  {
    return;
  }
  const int furthest = furthestReachedPathPoint(data);
  const int target = std::min(furthest + static_cast<int>(params_.at("offset_from_furthest")), n - 1);
  const Eigen::Index last = data.trajectories.x.cols() - 1;
  const Eigen::ArrayXf term = ((data.trajectories.x.col(last) - data.path.x(target)).square() +
                               (data.trajectories.y.col(last) - data.path.y(target)).square())
                                  .sqrt();
  addWeighted(costs, term, params_.at("weight"), params_.at("power"));
}

// ---------------------------------------------------------------- PathAlignCritic
PathAlignCritic::PathAlignCritic()
  : Critic({{"weight", 30.0},
            {"power", 1.0},
            {"threshold_to_consider", 0.5},
            {"trajectory_point_step", 4.0},
            {"max_path_occupancy_ratio", 0.07}})
{
}

void PathAlignCritic::score(const CriticData& data, Eigen::ArrayXf& costs)
{
  const int n = data.path.size();
  if (n == 0 || distanceToGoal(data) < params_.at("threshold_to_consider"))
  {
    return;
  }
  if (data.costmap != nullptr && !data.costmap->cells().empty())
  {
    int blocked = 0;
    for (int j = 0; j < n; ++j)
    {
      const uint8_t c = data.costmap->costAt(data.path.x(j), data.path.y(j));
      if (c >= costmap::kInscribedInflatedObstacle && c != costmap::kNoInformation)
        ++blocked;
    }
    if (static_cast<double>(blocked) > params_.at("max_path_occupancy_ratio") * n)
    {
      return;
    }
  }
  const auto& xs = data.trajectories.x;
  const auto& ys = data.trajectories.y;
  const Eigen::Index batch = xs.rows();
  const int step = std::max(1, static_cast<int>(params_.at("trajectory_point_step")));
  Eigen::ArrayXf sum = Eigen::ArrayXf::Zero(batch);
  Eigen::ArrayXf best(batch);
  int points = 0;
  for (Eigen::Index t = step - 1; t < xs.cols(); t += step)
  {
    ++points;
    best.setConstant(std::numeric_limits<float>::infinity());
    for (int j = 0; j < n; ++j)
    {
      best = best.min((xs.col(t) - data.path.x(j)).square() + (ys.col(t) - data.path.y(j)).square());
    }
    sum += best.sqrt();
  }
  if (points == 0)
  {
    return;
  }
  addWeighted(costs, sum / static_cast<float>(points), params_.at("weight"), params_.at("power"));
}

// ---------------------------------------------------------------- PathAngleCritic
PathAngleCritic::PathAngleCritic()
  : Critic({{"weight", 22.0},
            {"power", 1.0},
            {"offset_from_furthest", 4.0},
            {"threshold_to_consider", 0.5},
            {"max_angle_to_furthest", 0.785},
            {"forward_preference", 1.0}})
{
}

void PathAngleCritic::score(const CriticData& data, Eigen::ArrayXf& costs)
{
  const int n = data.path.size();
  if (n == 0 || distanceToGoal(data) < params_.at("threshold_to_consider"))
  {
    return;
  }
  const int furthest = furthestReachedPathPoint(data);
  const int target = std::min(furthest + static_cast<int>(params_.at("offset_from_furthest")), n - 1);
  const double tx = data.path.x(target);
  const double ty = data.path.y(target);
  const bool forward = params_.at("forward_preference") != 0.0;
  const auto wrap_abs = [forward](double a) {
    a = std::abs(std::remainder(a, 2.0 * M_PI));
    return forward ? a : std::min(a, M_PI - a);
  };
  const Pose2D& robot = data.state.pose;
  if (wrap_abs(std::atan2(ty - robot.y, tx - robot.x) - robot.theta) < params_.at("max_angle_to_furthest"))
  {
    return;
  }
  const Eigen::Index last = data.trajectories.x.cols() - 1;
  const Eigen::Index batch = data.trajectories.x.rows();
  Eigen::ArrayXf term(batch);
  for (Eigen::Index b = 0; b < batch; ++b)
  {
    const double px = data.trajectories.x(b, last);
    const double py = data.trajectories.y(b, last);
    term(b) = static_cast<float>(wrap_abs(std::atan2(ty - py, tx - px) - data.trajectories.yaw(b, last)));
  }
  addWeighted(costs, term, params_.at("weight"), params_.at("power"));
}

// ---------------------------------------------------------------- PreferForwardCritic
PreferForwardCritic::PreferForwardCritic() : Critic({{"weight", 50.0}, {"power", 1.0}, {"threshold_to_consider", 0.5}})
{
}

void PreferForwardCritic::score(const CriticData& data, Eigen::ArrayXf& costs)
{
  if (distanceToGoal(data) < params_.at("threshold_to_consider"))
  {
    return;
  }
  const Eigen::ArrayXf term = (-data.velocities.vx).max(0.0f).rowwise().sum() * data.model_dt;
  addWeighted(costs, term, params_.at("weight"), params_.at("power"));
}

}  // namespace mppi
}  // namespace e2map
