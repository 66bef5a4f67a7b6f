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

void applyControlLimits(const MppiConfig& config, MotionModel model, const Twist2D& current, ControlArrays& controls)
{
  const float dt = static_cast<float>(config.model_dt);
  controls.vx = controls.vx.max(static_cast<float>(config.vx_min)).min(static_cast<float>(config.vx_max));
  const float wz_max = static_cast<float>(config.wz_max);
  controls.wz = controls.wz.max(-wz_max).min(wz_max);
  limitRate(controls.vx, static_cast<float>(current.vx), static_cast<float>(config.ax_max) * dt);
  limitRate(controls.wz, static_cast<float>(current.wz), static_cast<float>(config.az_max) * dt);
  // The velocity limits win over the acceleration limits (a measured velocity beyond them
  // is brought back at once).
  controls.vx = controls.vx.max(static_cast<float>(config.vx_min)).min(static_cast<float>(config.vx_max));
  controls.wz = controls.wz.max(-wz_max).min(wz_max);
  if (model == MotionModel::kOmni)
  {
    const float vy_max = static_cast<float>(config.vy_max);
    controls.vy = controls.vy.max(-vy_max).min(vy_max);
    limitRate(controls.vy, static_cast<float>(current.vy), static_cast<float>(config.ay_max) * dt);
    controls.vy = controls.vy.max(-vy_max).min(vy_max);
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
  const bool has_vy = (controls.vy.size() == controls.vx.size()) && (controls.vy != 0.0f).any();
  // The heading of each step is rotated incrementally, (c, s) <- R(wz dt) (c, s), with
  // polynomial cos/sin of the small step angle (|a| <= 0.5 rad: error < 1e-8); larger steps
  // fall back to the library functions. This keeps the rollout free of per-point sin/cos.
  const float max_step = controls.wz.abs().maxCoeff() * dt;
  const bool small = max_step <= 0.5f;
  const float c0 = static_cast<float>(std::cos(start.theta));
  const float s0 = static_cast<float>(std::sin(start.theta));
  Eigen::ArrayXf c = Eigen::ArrayXf::Constant(batch, c0);
  Eigen::ArrayXf s = Eigen::ArrayXf::Constant(batch, s0);
  Eigen::ArrayXf a(batch), ca(batch), sa(batch), nc(batch);
  Eigen::ArrayXf x = Eigen::ArrayXf::Constant(batch, static_cast<float>(start.x));
  Eigen::ArrayXf y = Eigen::ArrayXf::Constant(batch, static_cast<float>(start.y));
  Eigen::ArrayXf yaw = Eigen::ArrayXf::Constant(batch, static_cast<float>(start.theta));
  for (Eigen::Index t = 0; t < time; ++t)
  {
    // Move with the heading before the step, then turn.
    if (has_vy)
    {
      x += (controls.vx.col(t) * c - controls.vy.col(t) * s) * dt;
      y += (controls.vx.col(t) * s + controls.vy.col(t) * c) * dt;
    }
    else
    {
      x += controls.vx.col(t) * c * dt;
      y += controls.vx.col(t) * s * dt;
    }
    a = controls.wz.col(t) * dt;
    yaw += a;
    if (small)
    {
      const Eigen::ArrayXf a2 = a.square();
      ca = 1.0f - a2 * (0.5f - a2 * (1.0f / 24.0f - a2 * (1.0f / 720.0f - a2 * (1.0f / 40320.0f))));
      sa = a * (1.0f - a2 * (1.0f / 6.0f - a2 * (1.0f / 120.0f - a2 * (1.0f / 5040.0f))));
    }
    else
    {
      ca = a.cos();
      sa = a.sin();
    }
    nc = c * ca - s * sa;
    s = s * ca + c * sa;
    c = nc;
    out.x.col(t) = x;
    out.y.col(t) = y;
    out.yaw.col(t) = yaw;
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
