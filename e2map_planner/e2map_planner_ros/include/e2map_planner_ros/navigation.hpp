#pragma once
// The e2map_navigation node (the role of move_base): owns the layered costmap, runs a global
// planner plugin and a local controller plugin, and offers move_base's interface
// (action move_base, topic move_base_simple/goal, service ~make_plan) so that rviz and
// existing move_base clients work unchanged. Emotion (Kim et al. 2024) reaches the plans
// through the costmap's emotion layer; a change of cost near the current path triggers an
// immediate replan while the controller keeps following the old path.
//
// Threads: the ROS callback thread (goals, cancel, odometry, costmap updates), a planner
// thread and a control thread. Neither waits for the other: plans are swapped under a mutex,
// the costmap is read through immutable snapshots.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <actionlib/server/action_server.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/GetPlan.h>
#include <nav_msgs/Odometry.h>
#include <pluginlib/class_loader.hpp>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "e2map_planner_ros/global_planner.hpp"
#include "e2map_planner_ros/local_controller.hpp"
#include "e2map_planner_ros/navigation_costmap.hpp"

namespace e2map
{

/// Parameters of the e2map_navigation node (private namespace). Defaults in-class.
struct NavigationConfig
{
  std::string base_global_planner{"e2map_planner/DStarPlanner"};  ///< global planner plugin
  std::string base_local_planner{"e2map_planner/MppiController"};  ///< local controller plugin
  double controller_frequency{10.0};      ///< Hz, control loop rate
  double planner_frequency{0.0};          ///< Hz, periodic replanning; 0 = only on goal, cost change or failure
  double costmap_update_frequency{5.0};   ///< Hz, layered costmap update rate
  double planner_patience{5.0};           ///< s, planning may fail this long before the goal is aborted
  double controller_patience{3.0};        ///< s, the controller may fail this long before the goal is aborted
  double xy_goal_tolerance{0.3};          ///< m, goal reached when the robot is this close (the paper's 0.3 m)
  double yaw_goal_tolerance{0.3};         ///< rad, heading tolerance when use_goal_yaw
  bool use_goal_yaw{false};               ///< also require the goal heading
  double replan_distance{0.5};            ///< m, cost changes this close to the remaining path trigger a replan
  double plan_tolerance{0.0};             ///< m, a blocked goal may move to a free cell this close
  std::string odom_topic{"odom"};         ///< nav_msgs/Odometry of the base (measured velocity)

  /// Empty when valid, else the reason naming the parameter.
  std::string validate() const;
};

class Navigation
{
public:
  /// Reads the parameters, builds the costmap (~costmap), loads the plugins and starts the
  /// threads. Throws std::runtime_error with a message when anything is invalid.
  Navigation();
  ~Navigation();
  Navigation(const Navigation&) = delete;
  Navigation& operator=(const Navigation&) = delete;

private:
  /// Goal that is being pursued (global frame) and the bookkeeping around it.
  using ActionServer = actionlib::ActionServer<move_base_msgs::MoveBaseAction>;

  struct GoalState
  {
    bool active{false};
    ActionServer::GoalHandle handle;
    geometry_msgs::PoseStamped goal;
    std::uint64_t id{0};             ///< increments with every accepted goal
    ros::Time started;
    ros::Time last_plan_ok;          ///< last successful plan (or goal start)
    std::vector<geometry_msgs::PoseStamped> plan;
    std::uint64_t plan_version{0};
    std::vector<std::uint8_t> near_path;  ///< costmap cells within replan_distance of the plan
    int near_width{0};
    int near_height{0};
    std::uint32_t last_plan_code{0};
    std::string last_plan_message;
  };

  /// How a goal ends.
  enum class End
  {
    Succeeded,
    Aborted,
    Preempted
  };

  // ROS callbacks (callback thread).
  void goalCallback(ActionServer::GoalHandle handle);
  void cancelCallback(ActionServer::GoalHandle handle);
  void simpleGoalCallback(const geometry_msgs::PoseStamped::ConstPtr& msg);
  void odomCallback(const nav_msgs::Odometry::ConstPtr& msg);
  void costmapTimer(const ros::TimerEvent& event);
  bool makePlanService(nav_msgs::GetPlan::Request& req, nav_msgs::GetPlan::Response& res);

  // Threads.
  void plannerLoop();
  void controlLoop();
  void controlCycle();

  /// Ends goal `id` if it is still the active one: stops the robot, schedules a controller
  /// reset and sets the action state with the text "<CODE>: message". goal_mutex_ held.
  void endGoalLocked(std::uint64_t id, End end, std::uint32_t code, const std::string& message);
  void requestPlan();
  void publishZero();
  void publishPath(ros::Publisher& pub, const std::vector<geometry_msgs::PoseStamped>& path);
  /// Marks the cells within replan_distance of `plan` in `state` (goal mutex held).
  void markNearPath(GoalState& state, const costmap::Costmap2D& grid) const;
  /// Runs the planner plugin (serialised between the planner thread and the service).
  std::uint32_t plan(const geometry_msgs::PoseStamped& start, const geometry_msgs::PoseStamped& goal,
                     double tolerance, std::vector<geometry_msgs::PoseStamped>& plan, std::string& message);

  ros::NodeHandle nh_;
  ros::NodeHandle private_nh_;
  ros::WallTime started_{ ros::WallTime::now() };
  NavigationConfig config_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  std::unique_ptr<NavigationCostmap> costmap_;

  // Loaders before the plugins they create.
  pluginlib::ClassLoader<GlobalPlanner> planner_loader_;
  pluginlib::ClassLoader<LocalController> controller_loader_;
  std::shared_ptr<GlobalPlanner> planner_;
  std::shared_ptr<LocalController> controller_;
  std::mutex planner_mutex_;  // makePlan is called from one thread at a time

  ActionServer action_server_;
  ros::Publisher cmd_pub_;
  ros::Publisher global_plan_pub_;
  ros::Publisher local_plan_pub_;
  ros::Publisher action_goal_pub_;
  ros::Subscriber simple_goal_sub_;
  ros::Subscriber odom_sub_;
  ros::ServiceServer make_plan_srv_;
  ros::Timer costmap_timer_;

  std::mutex goal_mutex_;
  GoalState state_;
  std::mutex odom_mutex_;
  geometry_msgs::Twist odom_twist_;

  std::mutex plan_request_mutex_;
  std::condition_variable plan_request_cv_;
  bool plan_requested_{false};

  std::atomic<bool> shutdown_{false};
  std::atomic<bool> robot_stopped_{true};
  std::atomic<bool> reset_controller_{false};

  // Control-thread state (only the control thread touches these).
  std::uint64_t control_plan_version_{0};
  bool control_has_plan_{false};
  std::uint64_t control_goal_id_{0};
  ros::Time control_last_ok_;
  std::thread planner_thread_;
  std::thread control_thread_;
};

}  // namespace e2map
