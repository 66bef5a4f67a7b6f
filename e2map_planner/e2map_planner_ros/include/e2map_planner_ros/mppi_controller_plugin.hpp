#pragma once
// Local controller plugin "e2map_planner/MppiController": the ROS shell of the ROS-free MPPI
// core (Williams et al., "Information Theoretic MPC for Model-Based Reinforcement Learning",
// ICRA 2017), which E2Map (Kim et al. 2024) uses to follow the D* path over the emotion cost.
// Works in the costmap's global frame. Publishes the sampled and the optimal trajectories
// as visualization_msgs/MarkerArray on ~<name>/trajectories, only while someone subscribes.

#include <memory>
#include <string>
#include <vector>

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
  /// sampled trajectories drawn, default 100). Throws std::runtime_error on invalid values.
  void initialize(const std::string& name, NavigationCostmap* costmap) override;

  /// See LocalController::setPlan.
  bool setPlan(const std::vector<geometry_msgs::PoseStamped>& plan) override;

  /// One MPPI optimisation on the newest costmap snapshot. Outcomes: SUCCESS, COLLISION
  /// (every sample collides), INVALID_PATH, NO_VALID_CMD, CONTROL_NOT_INITIALIZED.
  std::uint32_t computeVelocityCommands(const geometry_msgs::PoseStamped& pose, const geometry_msgs::Twist& velocity,
                                        geometry_msgs::Twist& cmd, std::string& message) override;

  /// The optimal trajectory of the last cycle.
  std::vector<geometry_msgs::PoseStamped> localPlan() const override { return local_plan_; }

  /// Zeroes the warm start (goal ended).
  void reset() override;

  /// The wrapped core (for tests).
  const mppi::MppiController& core() const { return *controller_; }

private:
  void publishMarkers(const mppi::MppiResult& result, const ros::Time& stamp);

  NavigationCostmap* costmap_{nullptr};
  std::string name_;
  // Declared before the controller: critics created by the loader must not outlive it.
  pluginlib::ClassLoader<mppi::Critic> critic_loader_;
  std::unique_ptr<mppi::MppiController> controller_;
  std::shared_ptr<const costmap::Costmap2D> fed_;  // snapshot last handed to the controller
  ros::Publisher marker_pub_;
  int visualize_samples_{100};
  std::vector<geometry_msgs::PoseStamped> local_plan_;
};

}  // namespace e2map
