#include "e2map_planner_ros/navigation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <nav_msgs/Path.h>
#include <tf2/utils.h>

namespace e2map
{
namespace
{
/// "DStarPlanner" from "e2map_planner/DStarPlanner" (the plugin's parameter namespace).
std::string shortName(const std::string& type)
{
  const std::size_t slash = type.rfind('/');
  return slash == std::string::npos ? type : type.substr(slash + 1);
}

/// Smallest signed difference b - a of two angles, in [-pi, pi].
double angleDiff(double a, double b) { return std::atan2(std::sin(b - a), std::cos(b - a)); }

bool positive(double v) { return std::isfinite(v) && v > 0.0; }
bool nonNegative(double v) { return std::isfinite(v) && v >= 0.0; }
}  // namespace

std::string NavigationConfig::validate() const
{
  if (base_global_planner.empty()) return "base_global_planner must name a plugin";
  if (base_local_planner.empty()) return "base_local_planner must name a plugin";
  if (!positive(controller_frequency)) return "controller_frequency must be > 0 Hz";
  if (!nonNegative(planner_frequency)) return "planner_frequency must be >= 0 Hz (0 = on demand)";
  if (!positive(costmap_update_frequency)) return "costmap_update_frequency must be > 0 Hz";
  if (!nonNegative(planner_patience)) return "planner_patience must be >= 0 s";
  if (!nonNegative(controller_patience)) return "controller_patience must be >= 0 s";
  if (!positive(xy_goal_tolerance)) return "xy_goal_tolerance must be > 0 m";
  if (!positive(yaw_goal_tolerance)) return "yaw_goal_tolerance must be > 0 rad";
  if (!nonNegative(replan_distance)) return "replan_distance must be >= 0 m";
  if (!nonNegative(plan_tolerance)) return "plan_tolerance must be >= 0 m";
  if (odom_topic.empty()) return "odom_topic must not be empty";
  return "";
}

Navigation::Navigation()
  : private_nh_("~")
  , tf_listener_(tf_buffer_)
  , planner_loader_("e2map_planner_ros", "e2map::GlobalPlanner")
  , controller_loader_("e2map_planner_ros", "e2map::LocalController")
  , action_server_(nh_, "move_base", [this](ActionServer::GoalHandle gh) { goalCallback(gh); },
                   [this](ActionServer::GoalHandle gh) { cancelCallback(gh); }, false)
{
  NavigationConfig& c = config_;
  private_nh_.param("base_global_planner", c.base_global_planner, c.base_global_planner);
  private_nh_.param("base_local_planner", c.base_local_planner, c.base_local_planner);
  private_nh_.param("controller_frequency", c.controller_frequency, c.controller_frequency);
  private_nh_.param("planner_frequency", c.planner_frequency, c.planner_frequency);
  private_nh_.param("costmap_update_frequency", c.costmap_update_frequency, c.costmap_update_frequency);
  private_nh_.param("planner_patience", c.planner_patience, c.planner_patience);
  private_nh_.param("controller_patience", c.controller_patience, c.controller_patience);
  private_nh_.param("xy_goal_tolerance", c.xy_goal_tolerance, c.xy_goal_tolerance);
  private_nh_.param("yaw_goal_tolerance", c.yaw_goal_tolerance, c.yaw_goal_tolerance);
  private_nh_.param("use_goal_yaw", c.use_goal_yaw, c.use_goal_yaw);
  private_nh_.param("replan_distance", c.replan_distance, c.replan_distance);
  private_nh_.param("plan_tolerance", c.plan_tolerance, c.plan_tolerance);
  private_nh_.param("odom_topic", c.odom_topic, c.odom_topic);
  const std::string error = c.validate();
  if (!error.empty())
  {
    throw std::runtime_error(private_nh_.getNamespace() + ": " + error);
  }

  costmap_ = std::make_unique<NavigationCostmap>(ros::NodeHandle(private_nh_, "costmap"), tf_buffer_);

  try
  {
    planner_ = planner_loader_.createUniqueInstance(c.base_global_planner);
  }
  catch (const pluginlib::PluginlibException& e)
  {
    throw std::runtime_error("cannot load the global planner '" + c.base_global_planner + "': " + e.what());
  }
  planner_->initialize(shortName(c.base_global_planner), costmap_.get());
  try
  {
    controller_ = controller_loader_.createUniqueInstance(c.base_local_planner);
  }
  catch (const pluginlib::PluginlibException& e)
  {
    throw std::runtime_error("cannot load the local controller '" + c.base_local_planner + "': " + e.what());
  }
  controller_->initialize(shortName(c.base_local_planner), costmap_.get());

  cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel", 1);
  global_plan_pub_ = private_nh_.advertise<nav_msgs::Path>("global_plan", 1, true);
  local_plan_pub_ = private_nh_.advertise<nav_msgs::Path>("local_plan", 1);
  action_goal_pub_ = nh_.advertise<move_base_msgs::MoveBaseActionGoal>("move_base/goal", 1);
  simple_goal_sub_ = nh_.subscribe<geometry_msgs::PoseStamped>(
      "move_base_simple/goal", 1, [this](const geometry_msgs::PoseStamped::ConstPtr& m) { simpleGoalCallback(m); });
  odom_sub_ = nh_.subscribe<nav_msgs::Odometry>(c.odom_topic, 1,
                                                [this](const nav_msgs::Odometry::ConstPtr& m) { odomCallback(m); });
  make_plan_srv_ = private_nh_.advertiseService("make_plan", &Navigation::makePlanService, this);
  costmap_timer_ = nh_.createTimer(ros::Duration(1.0 / c.costmap_update_frequency),
                                   [this](const ros::TimerEvent& e) { costmapTimer(e); });

  planner_thread_ = std::thread([this] { plannerLoop(); });
  control_thread_ = std::thread([this] { controlLoop(); });
  action_server_.start();
  ROS_INFO("e2map_navigation: planner %s, controller %s, control at %.1f Hz, goal tolerance %.2f m",
           c.base_global_planner.c_str(), c.base_local_planner.c_str(), c.controller_frequency, c.xy_goal_tolerance);
}

Navigation::~Navigation()
{
  shutdown_ = true;
  {
    std::lock_guard<std::mutex> lock(plan_request_mutex_);
    plan_requested_ = true;
  }
  plan_request_cv_.notify_all();
  if (planner_thread_.joinable())
  {
    planner_thread_.join();
  }
  if (control_thread_.joinable())
  {
    control_thread_.join();
  }
  costmap_timer_.stop();
  {
    std::lock_guard<std::mutex> lock(goal_mutex_);
    endGoalLocked(state_.id, End::Aborted, outcome::CONTROL_CANCELED, "the navigation node shuts down");
  }
}

// ---------------------------------------------------------------------------------------------
// Goals

void Navigation::goalCallback(ActionServer::GoalHandle handle)
{
  const move_base_msgs::MoveBaseGoalConstPtr goal = handle.getGoal();
  move_base_msgs::MoveBaseResult result;
  const geometry_msgs::PoseStamped& target = goal->target_pose;
  const auto& q = target.pose.orientation;
  const double qn = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  std::string reason;
  if (!std::isfinite(target.pose.position.x) || !std::isfinite(target.pose.position.y) || !std::isfinite(qn))
  {
    reason = outcome::name(outcome::INVALID_GOAL) + ": the goal pose is not finite";
  }
  else if (qn < 1e-6)
  {
    reason = outcome::name(outcome::INVALID_GOAL) + ": the goal has an invalid (zero) quaternion";
  }
  geometry_msgs::PoseStamped global_goal;
  if (reason.empty())
  {
    geometry_msgs::PoseStamped normalised = target;
    normalised.pose.orientation.x /= qn;
    normalised.pose.orientation.y /= qn;
    normalised.pose.orientation.z /= qn;
    normalised.pose.orientation.w /= qn;
    std::string error;
    if (!costmap_->toGlobalFrame(normalised, global_goal, &error))
    {
      reason = outcome::name(outcome::PLAN_TF_ERROR) + ": " + error;
    }
  }

  std::lock_guard<std::mutex> lock(goal_mutex_);
  if (state_.active)
  {
    // A new goal preempts the current one; the robot keeps moving (no stop in between).
    state_.handle.setCanceled(result, "preempted by a new goal");
    state_.active = false;
  }
  handle.setAccepted("");
  if (!reason.empty())
  {
    ROS_WARN("e2map_navigation: goal aborted: %s", reason.c_str());
    handle.setAborted(result, reason);
    publishZero();
    reset_controller_ = true;
    return;
  }
  state_.active = true;
  state_.handle = handle;
  state_.goal = global_goal;
  ++state_.id;
  state_.started = ros::Time::now();
  state_.last_plan_ok = state_.started;
  state_.plan.clear();
  ++state_.plan_version;
  state_.near_path.clear();
  state_.last_plan_code = outcome::SUCCESS;
  state_.last_plan_message.clear();
  reset_controller_ = true;
  ROS_INFO("e2map_navigation: new goal (%.2f, %.2f) in %s", global_goal.pose.position.x, global_goal.pose.position.y,
           global_goal.header.frame_id.c_str());
  requestPlan();
}

void Navigation::cancelCallback(ActionServer::GoalHandle handle)
{
  std::lock_guard<std::mutex> lock(goal_mutex_);
  if (state_.active && handle == state_.handle)
  {
    endGoalLocked(state_.id, End::Preempted, outcome::CONTROL_CANCELED, "canceled by the client");
  }
}

void Navigation::simpleGoalCallback(const geometry_msgs::PoseStamped::ConstPtr& msg)
{
  // Same path as an action client (like move_base): the goal id is generated by the server.
  move_base_msgs::MoveBaseActionGoal action_goal;
  action_goal.header.stamp = ros::Time::now();
  action_goal.goal.target_pose = *msg;
  action_goal_pub_.publish(action_goal);
}

void Navigation::endGoalLocked(std::uint64_t id, End end, std::uint32_t code, const std::string& message)
{
  if (!state_.active || state_.id != id)
  {
    return;
  }
  state_.active = false;
  state_.plan.clear();
  ++state_.plan_version;
  state_.near_path.clear();
  publishZero();
  reset_controller_ = true;
  move_base_msgs::MoveBaseResult result;
  const std::string text = outcome::name(code) + ": " + message;
  switch (end)
  {
    case End::Succeeded:
      ROS_INFO("e2map_navigation: goal reached (%s)", message.c_str());
      state_.handle.setSucceeded(result, text);
      break;
    case End::Aborted:
      ROS_WARN("e2map_navigation: goal aborted: %s", text.c_str());
      state_.handle.setAborted(result, text);
      break;
    case End::Preempted:
      ROS_INFO("e2map_navigation: goal canceled (%s)", message.c_str());
      state_.handle.setCanceled(result, text);
      break;
  }
}

// ---------------------------------------------------------------------------------------------
// Costmap, odometry, service

void Navigation::odomCallback(const nav_msgs::Odometry::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(odom_mutex_);
  odom_twist_ = msg->twist.twist;
}

void Navigation::costmapTimer(const ros::TimerEvent& /*event*/)
{
  std::vector<int> changed;
  std::string error;
  if (!costmap_->update(&changed, &error))
  {
    // The first seconds after start-up (tf and the map still arriving) are not worth a warning.
    if ((ros::WallTime::now() - started_).toSec() > 5.0)
    {
      ROS_WARN_THROTTLE(5.0, "e2map_navigation: costmap not updated: %s", error.c_str());
    }
    else
    {
      ROS_DEBUG("e2map_navigation: costmap not updated yet: %s", error.c_str());
    }
    return;
  }
  if (changed.empty())
  {
    return;
  }
  std::shared_ptr<const costmap::Costmap2D> grid = costmap_->snapshot();
  bool replan = false;
  {
    std::lock_guard<std::mutex> lock(goal_mutex_);
    if (!state_.active)
    {
      return;
    }
    if (state_.plan.empty() || !grid || state_.near_width != grid->sizeX() || state_.near_height != grid->sizeY() ||
        state_.near_path.size() != grid->cells().size())
    {
      replan = true;  // no plan yet (the map may just have arrived) or a new geometry
    }
    else
    {
      for (int c : changed)
      {
        if (c >= 0 && static_cast<std::size_t>(c) < state_.near_path.size() && state_.near_path[static_cast<std::size_t>(c)])
        {
          replan = true;
          break;
        }
      }
    }
  }
  if (replan)
  {
    ROS_DEBUG("e2map_navigation: %zu costmap cells changed near the path: replanning", changed.size());
    requestPlan();
  }
}

bool Navigation::makePlanService(nav_msgs::GetPlan::Request& req, nav_msgs::GetPlan::Response& res)
{
  res.plan.header.frame_id = costmap_->globalFrame();
  res.plan.header.stamp = ros::Time::now();
  std::string error;
  geometry_msgs::PoseStamped start;
  geometry_msgs::PoseStamped goal;
  if (req.start.header.frame_id.empty())
  {
    if (!costmap_->getRobotPose(start, &error))
    {
      ROS_WARN("e2map_navigation: make_plan: no start given and %s", error.c_str());
      return true;
    }
  }
  else if (!costmap_->toGlobalFrame(req.start, start, &error))
  {
    ROS_WARN("e2map_navigation: make_plan: %s", error.c_str());
    return true;
  }
  if (!costmap_->toGlobalFrame(req.goal, goal, &error))
  {
    ROS_WARN("e2map_navigation: make_plan: %s", error.c_str());
    return true;
  }
  const double tolerance = std::isfinite(req.tolerance) && req.tolerance > 0.0 ? req.tolerance : 0.0;
  const std::uint32_t code = plan(start, goal, tolerance, res.plan.poses, error);
  if (code != outcome::SUCCESS)
  {
    ROS_WARN("e2map_navigation: make_plan: %s: %s", outcome::name(code).c_str(), error.c_str());
    res.plan.poses.clear();
  }
  return true;
}

std::uint32_t Navigation::plan(const geometry_msgs::PoseStamped& start, const geometry_msgs::PoseStamped& goal,
                               double tolerance, std::vector<geometry_msgs::PoseStamped>& path, std::string& message)
{
  std::lock_guard<std::mutex> lock(planner_mutex_);
  double cost = 0.0;
  try
  {
    return planner_->makePlan(start, goal, tolerance, path, cost, message);
  }
  catch (const std::exception& e)
  {
    path.clear();
    message = std::string("planner plugin threw: ") + e.what();
    return outcome::PLAN_INTERNAL_ERROR;
  }
}

// ---------------------------------------------------------------------------------------------
// Planner thread

void Navigation::requestPlan()
{
  {
    std::lock_guard<std::mutex> lock(plan_request_mutex_);
    plan_requested_ = true;
  }
  plan_request_cv_.notify_one();
}

void Navigation::markNearPath(GoalState& state, const costmap::Costmap2D& grid) const
{
  state.near_width = grid.sizeX();
  state.near_height = grid.sizeY();
  state.near_path.assign(grid.cells().size(), 0);
  const int r = static_cast<int>(std::ceil(config_.replan_distance / grid.resolution()));
  std::vector<std::pair<int, int>> disc;
  for (int dy = -r; dy <= r; ++dy)
  {
    for (int dx = -r; dx <= r; ++dx)
    {
      if (dx * dx + dy * dy <= r * r)
      {
        disc.emplace_back(dx, dy);
      }
    }
  }
  Cell last{ -1000000, -1000000 };
  for (const auto& p : state.plan)
  {
    Cell c;
    if (!worldToCell(grid.geometry(), p.pose.position.x, p.pose.position.y, c) || c == last)
    {
      continue;
    }
    last = c;
    for (const auto& d : disc)
    {
      const int x = c.x + d.first;
      const int y = c.y + d.second;
      if (grid.inside(x, y))
      {
        state.near_path[static_cast<std::size_t>(grid.index(x, y))] = 1;
      }
    }
  }
}

void Navigation::plannerLoop()
{
  const double retry_period = config_.planner_frequency > 0.0 ? 1.0 / config_.planner_frequency : 0.25;
  while (!shutdown_)
  {
    bool requested = false;
    {
      std::unique_lock<std::mutex> lock(plan_request_mutex_);
      plan_request_cv_.wait_for(lock, std::chrono::duration<double>(retry_period),
                                [this] { return plan_requested_ || shutdown_.load(); });
      requested = plan_requested_;
      plan_requested_ = false;
    }
    if (shutdown_)
    {
      break;
    }
    geometry_msgs::PoseStamped goal;
    std::uint64_t id = 0;
    {
      std::lock_guard<std::mutex> lock(goal_mutex_);
      if (!state_.active)
      {
        continue;
      }
      // Without a request, replan only periodically or while the last attempt failed.
      const bool failing = state_.plan.empty() || state_.last_plan_code != outcome::SUCCESS;
      if (!requested && !(config_.planner_frequency > 0.0) && !failing)
      {
        continue;
      }
      goal = state_.goal;
      id = state_.id;
    }
    std::vector<geometry_msgs::PoseStamped> path;
    std::string message;
    geometry_msgs::PoseStamped start;
    std::uint32_t code = outcome::SUCCESS;
    const ros::WallTime t0 = ros::WallTime::now();
    if (!costmap_->getRobotPose(start, &message))
    {
      code = outcome::PLAN_TF_ERROR;
    }
    else
    {
      code = plan(start, goal, config_.plan_tolerance, path, message);
    }
    const double ms = (ros::WallTime::now() - t0).toSec() * 1e3;
    std::shared_ptr<const costmap::Costmap2D> grid = costmap_->snapshot();
    bool publish = false;
    {
      std::lock_guard<std::mutex> lock(goal_mutex_);
      if (!state_.active || state_.id != id)
      {
        continue;  // the goal ended or changed while planning
      }
      state_.last_plan_code = code;
      state_.last_plan_message = message;
      if (code == outcome::SUCCESS)
      {
        state_.plan = path;
        ++state_.plan_version;
        state_.last_plan_ok = ros::Time::now();
        if (grid)
        {
          markNearPath(state_, *grid);
        }
        publish = true;
        ROS_DEBUG("e2map_navigation: plan with %zu poses in %.2f ms (%s)", path.size(), ms, message.c_str());
      }
      else
      {
        const double failing_for = (ros::Time::now() - state_.last_plan_ok).toSec();
        ROS_WARN_THROTTLE(1.0, "e2map_navigation: planning failed for %.1f s: %s: %s", failing_for,
                          outcome::name(code).c_str(), message.c_str());
        if (failing_for >= config_.planner_patience)
        {
          endGoalLocked(id, End::Aborted, code, message + " (for " + std::to_string(config_.planner_patience) +
                                                    " s, planner_patience)");
        }
      }
    }
    if (publish)
    {
      publishPath(global_plan_pub_, path);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Control thread

void Navigation::publishZero()
{
  cmd_pub_.publish(geometry_msgs::Twist());
  robot_stopped_ = true;
}

void Navigation::publishPath(ros::Publisher& pub, const std::vector<geometry_msgs::PoseStamped>& path)
{
  nav_msgs::Path msg;
  msg.header.frame_id = costmap_->globalFrame();
  msg.header.stamp = ros::Time::now();
  msg.poses = path;
  pub.publish(msg);
}

void Navigation::controlLoop()
{
  ros::Rate rate(config_.controller_frequency);
  while (!shutdown_ && ros::ok())
  {
    controlCycle();
    rate.sleep();
  }
}

void Navigation::controlCycle()
{
  if (reset_controller_.exchange(false))
  {
    controller_->reset();
    control_has_plan_ = false;
    control_plan_version_ = std::numeric_limits<std::uint64_t>::max();  // fetch the plan again
  }
  geometry_msgs::PoseStamped goal;
  std::uint64_t id = 0;
  std::vector<geometry_msgs::PoseStamped> path;
  bool new_plan = false;
  bool active = false;
  {
    std::lock_guard<std::mutex> lock(goal_mutex_);
    active = state_.active;
    if (active)
    {
      goal = state_.goal;
      id = state_.id;
      if (state_.plan_version != control_plan_version_)
      {
        path = state_.plan;
        new_plan = !path.empty();
        control_plan_version_ = state_.plan_version;
        control_has_plan_ = new_plan;
      }
    }
  }
  if (!active)
  {
    if (!robot_stopped_)
    {
      publishZero();
    }
    return;
  }
  const ros::Time now = ros::Time::now();
  if (id != control_goal_id_)
  {
    control_goal_id_ = id;
    control_last_ok_ = now;
  }

  geometry_msgs::PoseStamped pose;
  std::string message;
  if (!costmap_->getRobotPose(pose, &message))
  {
    publishZero();
    if ((now - control_last_ok_).toSec() > config_.controller_patience)
    {
      std::lock_guard<std::mutex> lock(goal_mutex_);
      endGoalLocked(id, End::Aborted, outcome::CONTROL_TF_ERROR, message);
    }
    return;
  }

  // Goal reached?
  const double dx = goal.pose.position.x - pose.pose.position.x;
  const double dy = goal.pose.position.y - pose.pose.position.y;
  const double dist = std::hypot(dx, dy);
  const double dyaw = std::fabs(angleDiff(tf2::getYaw(pose.pose.orientation), tf2::getYaw(goal.pose.orientation)));
  if (dist <= config_.xy_goal_tolerance && (!config_.use_goal_yaw || dyaw <= config_.yaw_goal_tolerance))
  {
    std::lock_guard<std::mutex> lock(goal_mutex_);
    char buf[128];
    std::snprintf(buf, sizeof(buf), "goal reached, %.3f m from the goal", dist);
    endGoalLocked(id, End::Succeeded, outcome::SUCCESS, buf);
    return;
  }

  if (new_plan && !controller_->setPlan(path))
  {
    control_has_plan_ = false;
    publishZero();
    requestPlan();
    if ((now - control_last_ok_).toSec() > config_.controller_patience)
    {
      std::lock_guard<std::mutex> lock(goal_mutex_);
      endGoalLocked(id, End::Aborted, outcome::INVALID_PATH, "the controller refused the plan");
    }
    return;
  }
  if (!control_has_plan_)
  {
    // Waiting for the first plan: the planner's patience decides about aborting.
    publishZero();
    control_last_ok_ = now;
    return;
  }

  geometry_msgs::Twist velocity;
  {
    std::lock_guard<std::mutex> lock(odom_mutex_);
    velocity = odom_twist_;
  }
  geometry_msgs::Twist cmd;
  std::uint32_t code = outcome::CONTROL_INTERNAL_ERROR;
  try
  {
    code = controller_->computeVelocityCommands(pose, velocity, cmd, message);
  }
  catch (const std::exception& e)
  {
    message = std::string("controller plugin threw: ") + e.what();
  }
  publishPath(local_plan_pub_, controller_->localPlan());
  if (code == outcome::SUCCESS && std::isfinite(cmd.linear.x) && std::isfinite(cmd.linear.y) &&
      std::isfinite(cmd.angular.z))
  {
    cmd_pub_.publish(cmd);
    robot_stopped_ = false;
    control_last_ok_ = now;
    move_base_msgs::MoveBaseFeedback feedback;
    feedback.base_position = pose;
    std::lock_guard<std::mutex> lock(goal_mutex_);
    if (state_.active && state_.id == id)
    {
      state_.handle.publishFeedback(feedback);
    }
    return;
  }
  if (code == outcome::SUCCESS)
  {
    code = outcome::NO_VALID_CMD;
    message = "the controller returned a non-finite command";
  }
  publishZero();
  ROS_WARN_THROTTLE(1.0, "e2map_navigation: controller failed: %s: %s", outcome::name(code).c_str(), message.c_str());
  requestPlan();  // a fresh plan may get the controller going again
  if ((now - control_last_ok_).toSec() > config_.controller_patience)
  {
    std::lock_guard<std::mutex> lock(goal_mutex_);
    endGoalLocked(id, End::Aborted, code,
                  message + " (for " + std::to_string(config_.controller_patience) + " s, controller_patience)");
  }
}

}  // namespace e2map
