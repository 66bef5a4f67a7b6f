#include "e2map_planner_ros/mppi_controller_plugin.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <pluginlib/class_list_macros.hpp>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2/utils.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <visualization_msgs/MarkerArray.h>

#include "e2map_planner/mppi/critic_factory.hpp"

namespace e2map
{
namespace
{
template <typename T>
void readParam(const ros::NodeHandle& nh, const std::string& key, T& value)
{
  nh.param(key, value, value);
}

void readParam(const ros::NodeHandle& nh, const std::string& key, uint64_t& value)
{
  int v = static_cast<int>(value);
  nh.param(key, v, v);
  if (v < 0)
  {
    throw std::runtime_error(nh.getNamespace() + "/" + key + " must be >= 0");
  }
  value = static_cast<uint64_t>(v);
}

Outcome toOutcome(mppi::MppiCode code)
{
  switch (code)
  {
    case mppi::MppiCode::kOk:
      return Outcome::kOk;
    case mppi::MppiCode::kNoValidControl:
      return Outcome::kCollision;
    case mppi::MppiCode::kEmptyPath:
    case mppi::MppiCode::kInvalidPath:
      return Outcome::kInvalidPath;
    case mppi::MppiCode::kInvalidState:
      return Outcome::kNoValidCmd;
    case mppi::MppiCode::kInvalidCostGrid:
      return Outcome::kControlFailure;
    case mppi::MppiCode::kInvalidConfig:
    case mppi::MppiCode::kInvalidCritic:
      return Outcome::kControlInternalError;
  }
  return Outcome::kControlFailure;
}

geometry_msgs::Quaternion yawToQuaternion(double yaw)
{
  tf2::Quaternion q;
  q.setRPY(0.0, 0.0, yaw);
  return tf2::toMsg(q);
}

/// The MppiConfig from ~<name>/preset ("authors" or "default") and its fields by name; the
/// node's ~controller_frequency is the default of the warm-start shift. Throws on invalid values.
mppi::MppiConfig readConfig(const ros::NodeHandle& nh)
{
  std::string preset = "authors";
  nh.param("preset", preset, preset);
  mppi::MppiConfig config;
  if (preset == "authors")
  {
    config = mppi::MppiConfig::authorsPreset();
  }
  else if (preset != "default")
  {
    throw std::runtime_error(nh.getNamespace() + "/preset must be 'authors' or 'default', got '" + preset + "'");
  }
  ros::NodeHandle("~").param("controller_frequency", config.controller_frequency, config.controller_frequency);
  readParam(nh, "batch_size", config.batch_size);
  readParam(nh, "time_steps", config.time_steps);
  readParam(nh, "model_dt", config.model_dt);
  readParam(nh, "controller_frequency", config.controller_frequency);
  readParam(nh, "iteration_count", config.iteration_count);
  readParam(nh, "temperature", config.temperature);
  readParam(nh, "gamma", config.gamma);
  readParam(nh, "vx_std", config.vx_std);
  readParam(nh, "vy_std", config.vy_std);
  readParam(nh, "wz_std", config.wz_std);
  readParam(nh, "vx_max", config.vx_max);
  readParam(nh, "vx_min", config.vx_min);
  readParam(nh, "vy_max", config.vy_max);
  readParam(nh, "wz_max", config.wz_max);
  readParam(nh, "ax_max", config.ax_max);
  readParam(nh, "ay_max", config.ay_max);
  readParam(nh, "az_max", config.az_max);
  readParam(nh, "motion_model", config.motion_model);
  readParam(nh, "smoother_window", config.smoother_window);
  readParam(nh, "shift_control_sequence", config.shift_control_sequence);
  readParam(nh, "prune_distance", config.prune_distance);
  readParam(nh, "retry_attempt_limit", config.retry_attempt_limit);
  readParam(nh, "seed", config.seed);
  std::string error;
  if (!config.validate(&error))
  {
    throw std::runtime_error(nh.getNamespace() + ": " + error);
  }
  return config;
}

/// Overrides, for each critic, only the keys it declares from ~<name>/<critic name>/<key>.
void configureCritics(const ros::NodeHandle& nh, const std::vector<std::shared_ptr<mppi::Critic>>& critics)
{
  for (const auto& critic : critics)
  {
    ros::NodeHandle cnh(nh, critic->name());
    mppi::CriticParams overrides;
    for (const auto& kv : critic->parameters())
    {
      double v = kv.second;
      bool b = false;
      if (cnh.getParam(kv.first, v))
      {
        overrides[kv.first] = v;
      }
      else if (cnh.getParam(kv.first, b))
      {
        overrides[kv.first] = b ? 1.0 : 0.0;
      }
    }
    std::string error;
    if (!critic->configure(critic->name(), overrides, &error))
    {
      throw std::runtime_error(cnh.getNamespace() + ": " + error);
    }
  }
}

}  // namespace

MppiControllerPlugin::MppiControllerPlugin() : critic_loader_("e2map_planner", "e2map::mppi::Critic")
{
}

MppiControllerPlugin::~MppiControllerPlugin()
{
  controller_.reset();  // critics before their loader
}

void MppiControllerPlugin::initialize(const std::string& name, CostmapView* costmap)
{
  if (!costmap)
  {
    throw std::runtime_error(name + ": initialize() needs a costmap");
  }
  name_ = name;
  costmap_ = costmap;
  ros::NodeHandle nh("~/" + name);
  const mppi::MppiConfig config = readConfig(nh);
  controller_ = std::make_unique<mppi::MppiController>(config);
  const std::vector<std::shared_ptr<mppi::Critic>> critics = loadCritics(nh);
  configureCritics(nh, critics);
  const Result<mppi::MppiCode> status = controller_->setCritics(critics);
  if (!status.ok())
  {
    throw std::runtime_error(nh.getNamespace() + ": " + status.message);
  }
  nh.param("visualize_samples", visualize_samples_, visualize_samples_);
  visualize_samples_ = std::max(0, visualize_samples_);
  marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>("trajectories", 1);
  startReconfigure(nh);
  ROS_INFO("%s: MPPI %d samples x %d steps, dt %.3f s, lambda %.2f, %zu critics, %s", name_.c_str(), config.batch_size,
           config.time_steps, config.model_dt, config.temperature, critics.size(), config.motion_model.c_str());
}

std::vector<std::shared_ptr<mppi::Critic>> MppiControllerPlugin::loadCritics(const ros::NodeHandle& nh)
{
  // The core's default set, or the list under ~<name>/critics.
  XmlRpc::XmlRpcValue list;
  if (!nh.getParam("critics", list))
  {
    return mppi::defaultCritics();
  }
  if (list.getType() != XmlRpc::XmlRpcValue::TypeArray)
  {
    throw std::runtime_error(nh.getNamespace() + "/critics must be a list of {name, type}");
  }
  std::vector<std::shared_ptr<mppi::Critic>> critics;
  for (int i = 0; i < list.size(); ++i)
  {
    XmlRpc::XmlRpcValue& e = list[i];
    if (e.getType() != XmlRpc::XmlRpcValue::TypeStruct || !e.hasMember("name") || !e.hasMember("type") ||
        e["name"].getType() != XmlRpc::XmlRpcValue::TypeString ||
        e["type"].getType() != XmlRpc::XmlRpcValue::TypeString)
    {
      throw std::runtime_error(nh.getNamespace() + "/critics[" + std::to_string(i) + "]: expected {name, type}");
    }
    const std::string type = static_cast<std::string>(e["type"]);
    std::shared_ptr<mppi::Critic> critic = mppi::createCritic(type);
    if (!critic)
    {
      try
      {
        critic = critic_loader_.createUniqueInstance(type);
      }
      catch (const pluginlib::PluginlibException& ex)
      {
        throw std::runtime_error(nh.getNamespace() + "/critics: cannot load '" + type + "': " + ex.what());
      }
    }
    critic->configure(static_cast<std::string>(e["name"]), {}, nullptr);  // the instance name
    critics.push_back(critic);
  }
  return critics;
}

bool MppiControllerPlugin::setPlan(const std::vector<geometry_msgs::PoseStamped>& plan)
{
  if (!controller_)
  {
    return false;
  }
  std::vector<mppi::Pose2D> path;
  path.reserve(plan.size());
  for (const auto& p : plan)
  {
    path.push_back({p.pose.position.x, p.pose.position.y, tf2::getYaw(p.pose.orientation)});
  }
  const Result<mppi::MppiCode> status = controller_->setPath(path);
  if (!status.ok())
  {
    ROS_WARN("%s: plan refused: %s", name_.c_str(), status.message.c_str());
    return false;
  }
  return true;
}

Outcome MppiControllerPlugin::feedCostmap(std::string& message)
{
  std::shared_ptr<const costmap::Costmap2D> snapshot = costmap_->snapshot();
  if (snapshot && snapshot != fed_)
  {
    const Result<mppi::MppiCode> status = controller_->setCostmap(snapshot);  // read in place, no copy
    if (!status.ok())
    {
      message = "costmap refused by the controller: " + status.message;
      return Outcome::kControlFailure;
    }
    fed_ = snapshot;
  }
  return Outcome::kOk;
}

Outcome MppiControllerPlugin::computeVelocityCommands(const geometry_msgs::PoseStamped& pose,
                                                      const geometry_msgs::Twist& velocity, geometry_msgs::Twist& cmd,
                                                      std::string& message)
{
  cmd = geometry_msgs::Twist();
  if (!controller_ || !costmap_)
  {
    message = "controller plugin used before initialize()";
    return Outcome::kControlNotInitialized;
  }
  applyPendingConfig();
  const Outcome fed = feedCostmap(message);
  if (fed != Outcome::kOk)
  {
    return fed;
  }
  mppi::RobotState state;
  state.pose = {pose.pose.position.x, pose.pose.position.y, tf2::getYaw(pose.pose.orientation)};
  state.velocity = {velocity.linear.x, velocity.linear.y, velocity.angular.z};
  const bool want_markers = marker_pub_.getNumSubscribers() > 0;
  const mppi::MppiResult result = controller_->computeVelocity(state, want_markers);
  const ros::Time stamp = ros::Time::now();
  local_plan_.clear();
  for (const auto& p : result.optimal_trajectory)
  {
    geometry_msgs::PoseStamped ps;
    ps.header.frame_id = costmap_->globalFrame();
    ps.header.stamp = stamp;
    ps.pose.position.x = p.x;
    ps.pose.position.y = p.y;
    ps.pose.orientation = yawToQuaternion(p.theta);
    local_plan_.push_back(ps);
  }
  if (want_markers)
  {
    publishMarkers(result, stamp);
  }
  if (!result.ok())
  {
    message = std::string(mppi::toString(result.code)) + ": " + result.message;
    return toOutcome(result.code);
  }
  cmd.linear.x = result.cmd.vx;
  cmd.linear.y = result.cmd.vy;
  cmd.angular.z = result.cmd.wz;
  message.clear();
  return Outcome::kOk;
}

void MppiControllerPlugin::reset()
{
  if (controller_)
  {
    controller_->reset();
  }
  local_plan_.clear();
}

void MppiControllerPlugin::publishMarkers(const mppi::MppiResult& result, const ros::Time& stamp)
{
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker samples;
  samples.header.frame_id = costmap_->globalFrame();
  samples.header.stamp = stamp;
  samples.ns = "samples";
  samples.id = 0;
  samples.type = visualization_msgs::Marker::LINE_LIST;
  samples.action = visualization_msgs::Marker::ADD;
  samples.pose.orientation.w = 1.0;
  samples.scale.x = 0.01;
  const int batch = result.sampled.batch();
  const int time = result.sampled.time();
  if (batch > 0 && time > 1 && visualize_samples_ > 0 && result.sample_costs.size() == batch)
  {
    const int stride = std::max(1, batch / visualize_samples_);
    const float lo = result.sample_costs.minCoeff();
    const float hi = result.sample_costs.maxCoeff();
    for (int b = 0; b < batch; b += stride)
    {
      // Green = cheap, red = expensive (linear in the sample's total cost).
      const float c = hi > lo ? (result.sample_costs(b) - lo) / (hi - lo) : 0.0f;
      std_msgs::ColorRGBA color;
      color.r = c;
      color.g = 1.0f - c;
      color.b = 0.2f;
      color.a = 0.4f;
      for (int t = 0; t + 1 < time; ++t)
      {
        geometry_msgs::Point a;
        geometry_msgs::Point e;
        a.x = result.sampled.x(b, t);
        a.y = result.sampled.y(b, t);
        e.x = result.sampled.x(b, t + 1);
        e.y = result.sampled.y(b, t + 1);
        samples.points.push_back(a);
        samples.points.push_back(e);
        samples.colors.push_back(color);
        samples.colors.push_back(color);
      }
    }
  }
  if (samples.points.empty())
  {
    samples.action = visualization_msgs::Marker::DELETE;
  }
  array.markers.push_back(samples);

  visualization_msgs::Marker optimal;
  optimal.header = samples.header;
  optimal.ns = "optimal";
  optimal.id = 0;
  optimal.type = visualization_msgs::Marker::LINE_STRIP;
  optimal.action = visualization_msgs::Marker::ADD;
  optimal.pose.orientation.w = 1.0;
  optimal.scale.x = 0.03;
  optimal.color.r = 0.1f;
  optimal.color.g = 0.4f;
  optimal.color.b = 1.0f;
  optimal.color.a = 1.0f;
  for (const auto& p : result.optimal_trajectory)
  {
    geometry_msgs::Point q;
    q.x = p.x;
    q.y = p.y;
    optimal.points.push_back(q);
  }
  if (optimal.points.size() < 2)
  {
    optimal.points.clear();
    optimal.action = visualization_msgs::Marker::DELETE;
  }
  array.markers.push_back(optimal);
  marker_pub_.publish(array);
}

}  // namespace e2map

PLUGINLIB_EXPORT_CLASS(e2map::MppiControllerPlugin, e2map::LocalController)
