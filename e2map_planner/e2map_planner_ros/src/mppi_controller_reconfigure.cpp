#include "e2map_planner_ros/mppi_controller_plugin.hpp"

// dynamic_reconfigure of e2map_planner/MppiController (cfg/MppiController.cfg): the server
// runs in the ROS callback thread, the values reach the controller in the control thread.

#include <string>
#include <utility>
#include <vector>

namespace e2map
{
namespace
{
/// The MppiConfig fields that dynamic_reconfigure serves, with their .cfg counterparts.
std::vector<std::pair<double mppi::MppiConfig::*, double e2map_planner_ros::MppiControllerConfig::*>> mainFields()
{
  using M = mppi::MppiConfig;
  using C = e2map_planner_ros::MppiControllerConfig;
  return {{&M::temperature, &C::temperature}, {&M::gamma, &C::gamma},   {&M::vx_std, &C::vx_std},
          {&M::vy_std, &C::vy_std},           {&M::wz_std, &C::wz_std}, {&M::vx_max, &C::vx_max},
          {&M::vx_min, &C::vx_min},           {&M::vy_max, &C::vy_max}, {&M::wz_max, &C::wz_max}};
}

/// Pointers to the dynamic_reconfigure weight field of each critic type.
std::vector<std::pair<std::string, double e2map_planner_ros::MppiControllerConfig::*>> criticWeightFields()
{
  using C = e2map_planner_ros::MppiControllerConfig;
  return {{"ConstraintCritic", &C::constraint_critic_weight},
          {"CostMapCritic", &C::cost_map_critic_weight},
          {"GoalCritic", &C::goal_critic_weight},
          {"GoalAngleCritic", &C::goal_angle_critic_weight},
          {"PathFollowCritic", &C::path_follow_critic_weight},
          {"PathAlignCritic", &C::path_align_critic_weight},
          {"PathAngleCritic", &C::path_angle_critic_weight},
          {"PreferForwardCritic", &C::prefer_forward_critic_weight}};
}
}  // namespace

void MppiControllerPlugin::startReconfigure(const ros::NodeHandle& nh)
{
  // Start values: the effective configuration (preset + parameters) and the first critic of
  // each type (the cfg defaults would otherwise overwrite them).
  e2map_planner_ros::MppiControllerConfig current = e2map_planner_ros::MppiControllerConfig::__getDefault__();
  for (const auto& field : mainFields())
  {
    current.*field.second = controller_->config().*field.first;
  }
  for (const auto& field : criticWeightFields())
  {
    for (const auto& critic : controller_->critics())
    {
      if (critic->type() == field.first)
      {
        current.*field.second = critic->parameter("weight");
        break;
      }
    }
  }
  using Server = dynamic_reconfigure::Server<e2map_planner_ros::MppiControllerConfig>;
  dsrv_ = std::make_unique<Server>(reconfigure_server_mutex_, nh);
  dsrv_->updateConfig(current);
  dsrv_->setCallback([this](e2map_planner_ros::MppiControllerConfig& cfg, std::uint32_t) {
    std::lock_guard<std::mutex> lock(pending_mutex_);
    pending_ = cfg;
  });
}

void MppiControllerPlugin::applyPendingConfig()
{
  std::optional<e2map_planner_ros::MppiControllerConfig> pending;
  {
    std::lock_guard<std::mutex> lock(pending_mutex_);
    pending.swap(pending_);
  }
  if (!pending)
  {
    return;
  }
  mppi::MppiConfig config = controller_->config();
  bool changed = false;
  for (const auto& field : mainFields())
  {
    changed = changed || config.*field.first != (*pending).*field.second;
    config.*field.first = (*pending).*field.second;
  }
  if (changed)
  {
    const Result<mppi::MppiCode> status = controller_->configure(config);
    if (!status.ok())
    {
      ROS_WARN("%s: reconfiguration refused: %s", name_.c_str(), status.message.c_str());
    }
  }
  applyCriticWeights(*pending);
}

void MppiControllerPlugin::applyCriticWeights(const e2map_planner_ros::MppiControllerConfig& cfg)
{
  for (const auto& field : criticWeightFields())
  {
    for (const auto& critic : controller_->critics())
    {
      std::string error;
      if (critic->type() == field.first && critic->parameter("weight") != cfg.*field.second &&
          !critic->configure(critic->name(), {{"weight", cfg.*field.second}}, &error))
      {
        ROS_WARN("%s: %s", name_.c_str(), error.c_str());
      }
    }
  }
}

}  // namespace e2map
