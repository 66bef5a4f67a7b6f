#pragma once
// Creation of MPPI critics by type name without pluginlib (tests, standalone use).
// The same classes are exported through pluginlib under "e2map_mppi/<Type>".

#include <memory>
#include <string>
#include <vector>

#include "e2map_planner/mppi/critic.hpp"

namespace e2map
{
namespace mppi
{

/// Type names the factory knows: "ConstraintCritic", "CostMapCritic", "GoalCritic",
/// "GoalAngleCritic", "PathFollowCritic", "PathAlignCritic", "PathAngleCritic",
/// "PreferForwardCritic".
std::vector<std::string> availableCriticTypes();

/// Creates a critic by type ("GoalCritic" or the pluginlib name "e2map_mppi/GoalCritic"),
/// with default parameters and name() = type; nullptr for an unknown type.
std::shared_ptr<Critic> createCritic(const std::string& type);

/// The default critic set, in scoring order: ConstraintCritic, CostMapCritic, GoalCritic,
/// GoalAngleCritic, PathAlignCritic, PathFollowCritic, PathAngleCritic, PreferForwardCritic.
std::vector<std::shared_ptr<Critic>> defaultCritics();

}  // namespace mppi
}  // namespace e2map
