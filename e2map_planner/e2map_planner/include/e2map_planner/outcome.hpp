#pragma once
// Outcome codes of the navigation plugins, of the navigation supervisor and of the
// e2map_navigation node. The numbers are those of move_base_flex's GetPath / ExePath results
// (mbf_msgs), so an adapter to move_base_flex passes them through unchanged; 0 is success
// everywhere. ROS-free: the navigation supervisor (this package) and the plugins
// (e2map_planner_ros) share it.

#include <cstdint>
#include <string>

#include "e2map_core/result.hpp"

namespace e2map
{

/// Outcome of planning, control or a whole goal (mbf_msgs numbers).
enum class Outcome : std::uint32_t
{
  kOk = 0,  ///< mbf's SUCCESS: a plan (or command) was produced, the goal was reached

  // Global planner outcomes (mbf_msgs/GetPath).
  kPlanFailure = 50,         ///< unspecified planner failure
  kPlanCanceled = 51,        ///< planning was cancelled
  kInvalidStart = 52,        ///< start outside the map or in a blocked cell
  kInvalidGoal = 53,         ///< goal outside the map or in a blocked cell
  kNoPathFound = 54,         ///< start and goal are not connected
  kPlanPatExceeded = 55,     ///< no plan within planner_patience
  kEmptyPath = 56,           ///< the planner returned no poses
  kPlanTfError = 57,         ///< start/goal could not be transformed
  kPlanNotInitialized = 58,  ///< initialize() was not called
  kPlanInvalidPlugin = 59,   ///< the plugin could not be loaded
  kPlanInternalError = 60,   ///< a bug or an exception
  kPlanOutOfMap = 61,        ///< start or goal outside the costmap
  kPlanMapError = 62,        ///< no costmap yet / bad costmap

  // Local controller outcomes (mbf_msgs/ExePath).
  kControlFailure = 100,         ///< unspecified controller failure
  kControlCanceled = 101,        ///< cancelled by the client
  kNoValidCmd = 102,             ///< no admissible command this cycle
  kControlPatExceeded = 103,     ///< no valid command within controller_patience
  kCollision = 104,              ///< every sampled trajectory collides
  kRobotStuck = 106,             ///< commands are sent but the robot does not move
  kInvalidPath = 110,            ///< the plan given to the controller is unusable
  kControlTfError = 111,         ///< the robot pose is not available
  kControlNotInitialized = 112,  ///< initialize() was not called
  kControlInvalidPlugin = 113,   ///< the plugin could not be loaded
  kControlInternalError = 114,   ///< a bug or an exception
  kControlOutOfMap = 115         ///< the robot left the costmap
};

/// An outcome code plus its message.
using OutcomeResult = Result<Outcome>;

/// mbf's upper-case name of an outcome ("NO_PATH_FOUND", "SUCCESS" for kOk), "UNKNOWN_<n>"
/// otherwise. The action status text of e2map_navigation starts with it ("INVALID_GOAL: ...").
std::string mbfName(Outcome code);

/// snake_case name of an outcome ("ok", "no_path_found"), as result.hpp asks of every code enum.
std::string toString(Outcome code);

/// The mbf number of an outcome.
inline std::uint32_t toNumber(Outcome code)
{
  return static_cast<std::uint32_t>(code);
}

/// True for the planner range [50, 100) of failure codes.
inline bool isPlannerFailure(Outcome code)
{
  return toNumber(code) >= 50 && toNumber(code) < 100;
}

}  // namespace e2map
