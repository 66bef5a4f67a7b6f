// pluginlib registration of the MPPI critics (the only file of the MPPI part that sees
// pluginlib). Lookup names "e2map_mppi/<Type>", base class e2map::mppi::Critic.
#include <pluginlib/class_list_macros.hpp>

#include "e2map_planner/mppi/critic.hpp"
#include "e2map_planner/mppi/critics.hpp"

PLUGINLIB_EXPORT_CLASS(e2map::mppi::ConstraintCritic, e2map::mppi::Critic)
PLUGINLIB_EXPORT_CLASS(e2map::mppi::CostMapCritic, e2map::mppi::Critic)
PLUGINLIB_EXPORT_CLASS(e2map::mppi::GoalCritic, e2map::mppi::Critic)
PLUGINLIB_EXPORT_CLASS(e2map::mppi::GoalAngleCritic, e2map::mppi::Critic)
PLUGINLIB_EXPORT_CLASS(e2map::mppi::PathFollowCritic, e2map::mppi::Critic)
PLUGINLIB_EXPORT_CLASS(e2map::mppi::PathAlignCritic, e2map::mppi::Critic)
PLUGINLIB_EXPORT_CLASS(e2map::mppi::PathAngleCritic, e2map::mppi::Critic)
PLUGINLIB_EXPORT_CLASS(e2map::mppi::PreferForwardCritic, e2map::mppi::Critic)
