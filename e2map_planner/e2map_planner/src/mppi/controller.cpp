#include "e2map_planner/mppi/controller.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "e2map_planner/mppi/critic_factory.hpp"
#include "e2map_planner/mppi/motion_model.hpp"

namespace e2map
{
namespace mppi
{

const char* toString(MppiCode code)
{
  switch (code)
  {
    case MppiCode::kOk:
      return "ok";
    case MppiCode::kInvalidConfig:
      return "invalid_config";
    case MppiCode::kInvalidState:
      return "invalid_state";
    case MppiCode::kEmptyPath:
      return "empty_path";
    case MppiCode::kInvalidPath:
      return "invalid_path";
    case MppiCode::kInvalidCostGrid:
      return "invalid_cost_grid";
    case MppiCode::kInvalidCritic:
      return "invalid_critic";
    case MppiCode::kNoValidControl:
      return "no_valid_control";
  }
  return "unknown";
}

namespace
{
bool finitePose(const Pose2D& p)
{
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
}

// Largest spacing of the local path window handed to the critics, m.
constexpr double kMaxPathSpacing = 0.1;
}  // namespace

MppiController::MppiController(const MppiConfig& config)
{
  if (!configure(config).ok())
  {
    configure(MppiConfig());
  }
  critics_ = defaultCritics();
}

Result<MppiCode> MppiController::configure(const MppiConfig& config)
{
  std::string error;
  if (!config.validate(&error))
  {
    return Result<MppiCode>::failure(MppiCode::kInvalidConfig, "invalid MPPI config: " + error);
  }
  config_ = config;
  parseMotionModel(config_.motion_model, &model_);
  const int batch = config_.batch_size;
  const int time = config_.time_steps;
  eps_vx_.resize(batch, time);
  eps_wz_.resize(batch, time);
  if (model_ == MotionModel::kOmni)
    eps_vy_.resize(batch, time);
  else
    eps_vy_.resize(0, 0);
  velocities_.resize(batch, time);
  trajectories_.resize(batch, time);
  costs_.resize(batch);
  collision_.resize(batch);
  weights_.resize(batch);
  reset();
  return Result<MppiCode>::success();
}

Result<MppiCode> MppiController::setCritics(std::vector<std::shared_ptr<Critic>> critics)
{
  for (const auto& c : critics)
  {
    if (!c)
    {
      return Result<MppiCode>::failure(MppiCode::kInvalidCritic, "critic list contains a null critic");
    }
  }
  critics_ = std::move(critics);
  return Result<MppiCode>::success();
}

std::shared_ptr<Critic> MppiController::critic(const std::string& name) const
{
  for (const auto& c : critics_)
  {
    if (c->name() == name)
      return c;
  }
  return nullptr;
}

Result<MppiCode> MppiController::setPath(const std::vector<Pose2D>& path)
{
  if (path.empty())
  {
    return Result<MppiCode>::failure(MppiCode::kEmptyPath, "refused an empty path");
  }
  for (size_t i = 0; i < path.size(); ++i)
  {
    if (!finitePose(path[i]))
    {
      return Result<MppiCode>::failure(MppiCode::kInvalidPath, "path pose " + std::to_string(i) + " is not finite");
    }
  }
  path_ = path;
  path_start_ = -1;  // search the whole new path on the next call
  return Result<MppiCode>::success();
}

void MppiController::clearPath()
{
  path_.clear();
  path_start_ = -1;
}

Result<MppiCode> MppiController::setCostmap(std::shared_ptr<const costmap::Costmap2D> costmap)
{
  if (!costmap)
  {
    return Result<MppiCode>::failure(MppiCode::kInvalidCostGrid, "refused a null costmap");
  }
  const std::string error = costmap->geometry().validate();
  if (!error.empty())
  {
    return Result<MppiCode>::failure(MppiCode::kInvalidCostGrid,
                                     "refused a costmap of " + std::to_string(costmap->sizeX()) + " x " +
                                         std::to_string(costmap->sizeY()) + " cells: " + error);
  }
  costmap_ = std::move(costmap);
  return Result<MppiCode>::success();
}

void MppiController::clearCostmap()
{
  costmap_.reset();
}

void MppiController::reset()
{
  control_.reset(config_.time_steps);
  history_.clear();
  path_start_ = -1;
  if (config_.seed != 0)
  {
    noise_.seed(config_.seed);
  }
  else
  {
    std::random_device rd;
    noise_.seed((static_cast<uint64_t>(rd()) << 32) ^ rd());
  }
}

void MppiController::prunePath(const RobotState& state)
{
  const int n = static_cast<int>(path_.size());
  // Closest path point: over the whole path right after setPath/reset (the path may start
  // behind the robot), then within prune_distance (along the path) of the last closest one.
  const bool full_search = path_start_ < 0;
  path_start_ = std::min(std::max(path_start_, 0), n - 1);
  double arc = 0.0;
  double best = std::numeric_limits<double>::infinity();
  int closest = path_start_;
  for (int j = path_start_; j < n; ++j)
  {
    if (j > path_start_ && !full_search)
    {
      arc += std::hypot(path_[j].x - path_[j - 1].x, path_[j].y - path_[j - 1].y);
      if (arc > config_.prune_distance)
        break;
    }
    const double d = std::hypot(path_[j].x - state.pose.x, path_[j].y - state.pose.y);
    if (d < best)
    {
      best = d;
      closest = j;
    }
  }
  path_start_ = closest;
  // The window: from the closest point on for prune_distance, densified to kMaxPathSpacing.
  std::vector<float> xs, ys, yaws;
  xs.push_back(static_cast<float>(path_[closest].x));
  ys.push_back(static_cast<float>(path_[closest].y));
  yaws.push_back(static_cast<float>(path_[closest].theta));
  arc = 0.0;
  for (int j = closest + 1; j < n && arc < config_.prune_distance; ++j)
  {
    const double seg = std::hypot(path_[j].x - path_[j - 1].x, path_[j].y - path_[j - 1].y);
    const int pieces = std::max(1, static_cast<int>(std::ceil(seg / kMaxPathSpacing)));
    for (int k = 1; k <= pieces; ++k)
    {
      const double a = static_cast<double>(k) / pieces;
      xs.push_back(static_cast<float>(path_[j - 1].x + a * (path_[j].x - path_[j - 1].x)));
      ys.push_back(static_cast<float>(path_[j - 1].y + a * (path_[j].y - path_[j - 1].y)));
      yaws.push_back(static_cast<float>(path_[j].theta));
    }
    arc += seg;
  }
  local_path_.x = Eigen::Map<Eigen::ArrayXf>(xs.data(), static_cast<Eigen::Index>(xs.size()));
  local_path_.y = Eigen::Map<Eigen::ArrayXf>(ys.data(), static_cast<Eigen::Index>(ys.size()));
  local_path_.yaw = Eigen::Map<Eigen::ArrayXf>(yaws.data(), static_cast<Eigen::Index>(yaws.size()));
}

void MppiController::generateNoisedControls(const RobotState& state)
{
  noise_.fill(eps_vx_, static_cast<float>(config_.vx_std));
  noise_.fill(eps_wz_, static_cast<float>(config_.wz_std));
  velocities_.vx = eps_vx_.rowwise() + control_.vx.transpose();
  velocities_.wz = eps_wz_.rowwise() + control_.wz.transpose();
  if (model_ == MotionModel::kOmni)
  {
    noise_.fill(eps_vy_, static_cast<float>(config_.vy_std));
    velocities_.vy = eps_vy_.rowwise() + control_.vy.transpose();
  }
  applyControlLimits(config_, model_, state.velocity, velocities_);
  rollout(velocities_, state.pose, static_cast<float>(config_.model_dt), trajectories_);
}

void MppiController::evaluateTrajectories(const RobotState& state)
{
  costs_.setZero();
  collision_.setConstant(false);
  int furthest = -1;
  const Pose2D& goal = path_.back();
  CriticData data{
      state,  trajectories_, velocities_, local_path_, goal, costmap_.get(), static_cast<float>(config_.model_dt),
      model_, config_,       collision_,  furthest};
  for (const auto& c : critics_)
  {
    c->score(data, costs_);
  }
  // Control cost gamma * sum_t u_t^T Sigma^-1 (v_t - u_t), per channel: (V u - u.u) / std^2.
  if (config_.gamma > 0.0)
  {
    const auto add = [this](const Eigen::ArrayXXf& v, const Eigen::ArrayXf& u, double stddev) {
      const float k = static_cast<float>(config_.gamma / (stddev * stddev));
      costs_ += k * ((v.matrix() * u.matrix()).array() - u.square().sum());
    };
    add(velocities_.vx, control_.vx, config_.vx_std);
    add(velocities_.wz, control_.wz, config_.wz_std);
    if (model_ == MotionModel::kOmni)
      add(velocities_.vy, control_.vy, config_.vy_std);
  }
}

void MppiController::updateControlSequence()
{
  const float min_cost = costs_.minCoeff();
  weights_ = (-(costs_ - min_cost) / static_cast<float>(config_.temperature)).exp();
  weights_ /= weights_.sum();
  control_.vx = (velocities_.vx.matrix().transpose() * weights_.matrix()).array();
  control_.wz = (velocities_.wz.matrix().transpose() * weights_.matrix()).array();
  if (model_ == MotionModel::kOmni)
    control_.vy = (velocities_.vy.matrix().transpose() * weights_.matrix()).array();
  else
    control_.vy.setZero();
  if (config_.smoother_window > 1)
  {
    std::vector<float> hx, hy, hw;
    for (const Twist2D& h : history_)
    {
      hx.push_back(static_cast<float>(h.vx));
      hy.push_back(static_cast<float>(h.vy));
      hw.push_back(static_cast<float>(h.wz));
    }
    savitzkyGolaySmooth(control_.vx, hx, config_.smoother_window);
    savitzkyGolaySmooth(control_.wz, hw, config_.smoother_window);
    if (model_ == MotionModel::kOmni)
      savitzkyGolaySmooth(control_.vy, hy, config_.smoother_window);
  }
  control_.vx = control_.vx.max(static_cast<float>(config_.vx_min)).min(static_cast<float>(config_.vx_max));
  control_.vy = control_.vy.max(static_cast<float>(-config_.vy_max)).min(static_cast<float>(config_.vy_max));
  control_.wz = control_.wz.max(static_cast<float>(-config_.wz_max)).min(static_cast<float>(config_.wz_max));
}

void MppiController::shiftControlSequence()
{
  if (!config_.shift_control_sequence)
    return;
  const int steps = static_cast<int>(std::lround(1.0 / (config_.controller_frequency * config_.model_dt)));
  const int time = control_.time();
  if (steps < 1)
    return;
  const int s = std::min(steps, time - 1);
  for (Eigen::ArrayXf* a : {&control_.vx, &control_.vy, &control_.wz})
  {
    const Eigen::ArrayXf tail = a->tail(time - s);
    a->head(time - s) = tail;
    a->tail(s).setConstant(tail(tail.size() - 1));
  }
}

Twist2D MppiController::clampCommand(const Twist2D& cmd, const Twist2D& current) const
{
  const double dt = config_.model_dt;
  auto clamp2 = [](double v, double lo, double hi) { return std::min(std::max(v, lo), hi); };
  // Acceleration first, then the velocity limits, which win.
  Twist2D out;
  out.vx = clamp2(cmd.vx, current.vx - config_.ax_max * dt, current.vx + config_.ax_max * dt);
  out.vx = clamp2(out.vx, config_.vx_min, config_.vx_max);
  out.wz = clamp2(cmd.wz, current.wz - config_.az_max * dt, current.wz + config_.az_max * dt);
  out.wz = clamp2(out.wz, -config_.wz_max, config_.wz_max);
  if (model_ == MotionModel::kOmni)
  {
    out.vy = clamp2(cmd.vy, current.vy - config_.ay_max * dt, current.vy + config_.ay_max * dt);
    out.vy = clamp2(out.vy, -config_.vy_max, config_.vy_max);
  }
  return out;
}

void MppiController::rolloutOptimal(const RobotState& state, std::vector<Pose2D>* out) const
{
  ControlArrays one;
  one.vx = control_.vx.transpose();
  one.vy = control_.vy.transpose();
  one.wz = control_.wz.transpose();
  Trajectories traj;
  rollout(one, state.pose, static_cast<float>(config_.model_dt), traj);
  out->resize(static_cast<size_t>(traj.time()));
  for (int t = 0; t < traj.time(); ++t)
  {
    (*out)[static_cast<size_t>(t)] = Pose2D{traj.x(0, t), traj.y(0, t), traj.yaw(0, t)};
  }
}

MppiResult MppiController::computeVelocity(const RobotState& state, bool return_samples)
{
  MppiResult result;
  const Twist2D& v = state.velocity;
  if (!finitePose(state.pose) || !std::isfinite(v.vx) || !std::isfinite(v.vy) || !std::isfinite(v.wz))
  {
    result.code = MppiCode::kInvalidState;
    result.message = "robot state contains NaN or infinite values";
    return result;
  }
  if (path_.empty())
  {
    result.code = MppiCode::kEmptyPath;
    result.message = "no path set";
    return result;
  }
  prunePath(state);

  bool valid = false;
  for (int attempt = 0; attempt <= config_.retry_attempt_limit && !valid; ++attempt)
  {
    if (attempt > 0)
    {
      control_.reset(config_.time_steps);  // every sample collided: restart from standstill
    }
    for (int it = 0; it < config_.iteration_count; ++it)
    {
      generateNoisedControls(state);
      evaluateTrajectories(state);
      updateControlSequence();
    }
    valid = !collision_.all();
  }
  result.min_cost = costs_.minCoeff();
  result.colliding_samples = static_cast<int>(collision_.count());
  if (return_samples)
  {
    result.sampled = trajectories_;
    result.sample_costs = costs_;
  }
  if (!valid)
  {
    result.code = MppiCode::kNoValidControl;
    result.message = "all " + std::to_string(config_.batch_size) + " sampled trajectories collide after " +
                     std::to_string(config_.retry_attempt_limit + 1) + " attempt(s)";
    control_.reset(config_.time_steps);
    history_.clear();
    return result;
  }
  rolloutOptimal(state, &result.optimal_trajectory);
  result.cmd = clampCommand(Twist2D{control_.vx(0), control_.vy(0), control_.wz(0)}, state.velocity);
  history_.push_back(result.cmd);
  const size_t keep = static_cast<size_t>(std::max(config_.smoother_window / 2, 1));
  if (history_.size() > keep)
  {
    history_.erase(history_.begin(), history_.end() - static_cast<long>(keep));
  }
  shiftControlSequence();
  return result;
}

}  // namespace mppi
}  // namespace e2map
