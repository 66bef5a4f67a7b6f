#pragma once
// Local controller plugin "e2map_planner/MppiController": the ROS shell of the ROS-free MPPI
// core (Williams et al., "Information Theoretic MPC for Model-Based Reinforcement Learning",
// ICRA 2017), which E2Map (Kim et al. 2024) uses to follow the D* path over the emotion cost.
// Works in the costmap's global frame. Publishes the sampled and the optimal trajectories
// as visualization_msgs/MarkerArray on ~<name>/trajectories, only while someone subscribes.

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <boost/thread/recursive_mutex.hpp>
#include <dynamic_reconfigure/server.h>
#include <e2map_planner_ros/MppiControllerConfig.h>
#include <pluginlib/class_loader.hpp>
#include <ros/ros.h>

#include "e2map_planner/mppi/controller.hpp"
#include "e2map_planner_ros/local_controller.hpp"

namespace e2map
{

class MppiControllerPlugin : public LocalController
{
public:
  MppiControllerPlugin();
  ~MppiControllerPlugin() override;

  /// Reads ~<name>/preset ("authors": Kim et al.'s 2000 x 15, dt 0.1 s, lambda 3; "default":
  /// MppiConfig's in-class defaults), then any MppiConfig field by its name, the critic list
  /// ~<name>/critics ([{name, type}], default: the core's default set) with each critic's
  /// parameters under ~<name>/<critic name>/, and ~<name>/visualize_samples (max number of
  /// sampled trajectories drawn, default 100); serves dynamic_reconfigure
  /// (cfg/MppiController.cfg: temperature, gamma, noise, velocity limits, critic weights)
  /// under ~<name>/. Throws std::runtime_error on invalid values.
  void initialize(const std::string& name, CostmapView* costmap) override;

  /// See LocalController::setPlan.
  bool setPlan(const std::vector<geometry_msgs::PoseStamped>& plan) override;

  /// One MPPI optimisation on the newest costmap snapshot, after applying any reconfigured
  /// parameters. Outcomes: kOk, kCollision (every sample collides), kInvalidPath,
  /// kNoValidCmd, kControlFailure, kControlNotInitialized.
  Outcome computeVelocityCommands(const geometry_msgs::PoseStamped& pose, const geometry_msgs::Twist& velocity,
                                  geometry_msgs::Twist& cmd, std::string& message) override;

  /// The optimal trajectory of the last cycle.
  std::vector<geometry_msgs::PoseStamped> localPlan() const override { return local_plan_; }

  /// Zeroes the warm start (goal ended).
  void reset() override;

  /// The wrapped core (for tests).
  const mppi::MppiController& core() const { return *controller_; }

private:
  void publishMarkers(const mppi::MppiResult& result, const ros::Time& stamp);
  /// The critic list ~<name>/critics ([{name, type}], built in or pluginlib), else the defaults.
  std::vector<std::shared_ptr<mppi::Critic>> loadCritics(const ros::NodeHandle& nh);
  /// Starts the dynamic_reconfigure server with the effective values.
  void startReconfigure(const ros::NodeHandle& nh);
  /// Applies reconfigured values (control thread): main parameters restart the optimiser.
  void applyPendingConfig();
  /// Sets the weight of every critic of each type from `cfg`.
  void applyCriticWeights(const e2map_planner_ros::MppiControllerConfig& cfg);
  /// Copies a new costmap snapshot into the controller.
  Outcome feedCostmap(std::string& message);

  CostmapView* costmap_{nullptr};
  std::string name_;
  // Declared before the controller: critics created by the loader must not outlive it.
  pluginlib::ClassLoader<mppi::Critic> critic_loader_;
  std::unique_ptr<mppi::MppiController> controller_;
  std::shared_ptr<const costmap::Costmap2D> fed_;  // snapshot last copied into the controller
  ros::Publisher marker_pub_;
  int visualize_samples_{100};
  std::vector<geometry_msgs::PoseStamped> local_plan_;
  std::mutex pending_mutex_;
  std::optional<e2map_planner_ros::MppiControllerConfig> pending_;  // set by the reconfigure callback
  boost::recursive_mutex reconfigure_server_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<e2map_planner_ros::MppiControllerConfig>> dsrv_;
};

}  // namespace e2map
