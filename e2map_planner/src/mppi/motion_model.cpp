#include "e2map_planner/mppi/motion_model.hpp"

#include <algorithm>

namespace e2map
{
namespace mppi
{

namespace
{
// Clamps column t of `a` to [prev - d, prev + d] with prev = column t-1 (or `first` for t=0).
void limitRate(Eigen::ArrayXXf& a, float first, float d)
{
  if (a.cols() == 0)
  {
    return;
  }
  a.col(0) = a.col(0).max(first - d).min(first + d);
  for (Eigen::Index t = 1; t < a.cols(); ++t)
  {
    a.col(t) = a.col(t).max(a.col(t - 1) - d).min(a.col(t - 1) + d);
  }
}
}  // namespace

void applyControlLimits(const MppiConfig& config, MotionModel model, const Twist2D& current,
                        ControlArrays& controls)
{
  const float dt = static_cast<float>(config.model_dt);
  controls.vx = controls.vx.max(static_cast<float>(config.vx_min)).min(static_cast<float>(config.vx_max));
  const float wz_max = static_cast<float>(config.wz_max);
  controls.wz = controls.wz.max(-wz_max).min(wz_max);
  limitRate(controls.vx, static_cast<float>(current.vx), static_cast<float>(config.ax_max) * dt);
  limitRate(controls.wz, static_cast<float>(current.wz), static_cast<float>(config.az_max) * dt);
  if (model == MotionModel::Omni)
  {
    const float vy_max = static_cast<float>(config.vy_max);
    controls.vy = controls.vy.max(-vy_max).min(vy_max);
    limitRate(controls.vy, static_cast<float>(current.vy), static_cast<float>(config.ay_max) * dt);
  }
  else
  {
    controls.vy.setZero(controls.vx.rows(), controls.vx.cols());
  }
}

void rollout(const ControlArrays& controls, const Pose2D& start, float dt, Trajectories& out)
{
  const Eigen::Index batch = controls.vx.rows();
  const Eigen::Index time = controls.vx.cols();
  out.resize(static_cast<int>(batch), static_cast<int>(time));
  if (time == 0)
  {
    return;
  }
  // Heading after each step (cumulative sum over the time columns).
  out.yaw.col(0) = static_cast<float>(start.theta) + controls.wz.col(0) * dt;
  for (Eigen::Index t = 1; t < time; ++t)
  {
    out.yaw.col(t) = out.yaw.col(t - 1) + controls.wz.col(t) * dt;
  }
  // Displacements with the heading before each step (yaw_t = yaw_{t+1} - wz_t dt).
  const auto yaw_before = out.yaw - controls.wz * dt;
  const bool has_vy = (controls.vy.size() == controls.vx.size()) && (controls.vy != 0.0f).any();
  if (has_vy)
  {
    out.x = (controls.vx * yaw_before.cos() - controls.vy * yaw_before.sin()) * dt;
    out.y = (controls.vx * yaw_before.sin() + controls.vy * yaw_before.cos()) * dt;
  }
  else
  {
    out.x = controls.vx * yaw_before.cos() * dt;
    out.y = controls.vx * yaw_before.sin() * dt;
  }
  out.x.col(0) += static_cast<float>(start.x);
  out.y.col(0) += static_cast<float>(start.y);
  for (Eigen::Index t = 1; t < time; ++t)
  {
    out.x.col(t) += out.x.col(t - 1);
    out.y.col(t) += out.y.col(t - 1);
  }
}

Eigen::ArrayXf savitzkyGolayCoefficients(int window)
{
  if (window < 1)
  {
    window = 1;
  }
  if (window % 2 == 0)
  {
    ++window;
  }
  const int m = window / 2;
  Eigen::ArrayXf c(window);
  if (m == 0)
  {
    c(0) = 1.0f;
    return c;
  }
  // Quadratic least-squares fit over 2m+1 equally spaced points, evaluated at the centre.
  const double denom = static_cast<double>((2 * m - 1) * (2 * m + 1) * (2 * m + 3));
  const double base = 3.0 * (3.0 * m * m + 3.0 * m - 1.0);
  for (int i = -m; i <= m; ++i)
  {
    c(i + m) = static_cast<float>((base - 15.0 * i * i) / denom);
  }
  return c;
}

void savitzkyGolaySmooth(Eigen::ArrayXf& values, const std::vector<float>& history, int window)
{
  const Eigen::Index n = values.size();
  if (window <= 1 || n == 0)
  {
    return;
  }
  const Eigen::ArrayXf c = savitzkyGolayCoefficients(window);
  const int m = static_cast<int>(c.size()) / 2;
  Eigen::ArrayXf padded(n + 2 * m);
  const int have = static_cast<int>(std::min<size_t>(history.size(), static_cast<size_t>(m)));
  const float first = have > 0 ? history[history.size() - static_cast<size_t>(have)] : values(0);
  for (int i = 0; i < m - have; ++i)
  {
    padded(i) = first;
  }
  for (int i = 0; i < have; ++i)
  {
    padded(m - have + i) = history[history.size() - static_cast<size_t>(have) + static_cast<size_t>(i)];
  }
  padded.segment(m, n) = values;
  padded.tail(m).setConstant(values(n - 1));
  for (Eigen::Index i = 0; i < n; ++i)
  {
    values(i) = (padded.segment(i, c.size()) * c).sum();
  }
}

}  // namespace mppi
}  // namespace e2map
