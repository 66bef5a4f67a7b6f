#pragma once
// Outcome codes of the navigation plugins and of the e2map_navigation node.
// The numbers are those of move_base_flex's GetPath / ExePath results (mbf_msgs), so an
// adapter to move_base_flex passes them through unchanged; 0 is success everywhere.

#include <cstdint>
#include <string>

namespace e2map
{
namespace outcome
{
// Global planner outcomes (mbf_msgs/GetPath).
constexpr std::uint32_t SUCCESS = 0;           ///< a plan (or command) was produced
constexpr std::uint32_t PLAN_FAILURE = 50;     ///< unspecified planner failure
constexpr std::uint32_t PLAN_CANCELED = 51;    ///< planning was cancelled
constexpr std::uint32_t INVALID_START = 52;    ///< start outside the map or in a blocked cell
constexpr std::uint32_t INVALID_GOAL = 53;     ///< goal outside the map or in a blocked cell
constexpr std::uint32_t NO_PATH_FOUND = 54;    ///< start and goal are not connected
constexpr std::uint32_t PLAN_PAT_EXCEEDED = 55;  ///< no plan within planner_patience
constexpr std::uint32_t EMPTY_PATH = 56;       ///< the planner returned no poses
constexpr std::uint32_t PLAN_TF_ERROR = 57;    ///< start/goal could not be transformed
constexpr std::uint32_t PLAN_NOT_INITIALIZED = 58;  ///< initialize() was not called
constexpr std::uint32_t PLAN_INVALID_PLUGIN = 59;   ///< the plugin could not be loaded
constexpr std::uint32_t PLAN_INTERNAL_ERROR = 60;   ///< a bug or an exception
constexpr std::uint32_t PLAN_OUT_OF_MAP = 61;  ///< start or goal outside the costmap
constexpr std::uint32_t PLAN_MAP_ERROR = 62;   ///< no costmap yet / bad costmap

// Local controller outcomes (mbf_msgs/ExePath).
constexpr std::uint32_t CONTROL_FAILURE = 100;      ///< unspecified controller failure
constexpr std::uint32_t CONTROL_CANCELED = 101;     ///< cancelled by the client
constexpr std::uint32_t NO_VALID_CMD = 102;         ///< no admissible command this cycle
constexpr std::uint32_t CONTROL_PAT_EXCEEDED = 103; ///< no valid command within controller_patience
constexpr std::uint32_t COLLISION = 104;            ///< every sampled trajectory collides
constexpr std::uint32_t ROBOT_STUCK = 106;          ///< commands are sent but the robot does not move
constexpr std::uint32_t INVALID_PATH = 110;         ///< the plan given to the controller is unusable
constexpr std::uint32_t CONTROL_TF_ERROR = 111;     ///< the robot pose is not available
constexpr std::uint32_t CONTROL_NOT_INITIALIZED = 112;  ///< initialize() was not called
constexpr std::uint32_t CONTROL_INVALID_PLUGIN = 113;   ///< the plugin could not be loaded
constexpr std::uint32_t CONTROL_INTERNAL_ERROR = 114;   ///< a bug or an exception
constexpr std::uint32_t CONTROL_OUT_OF_MAP = 115;   ///< the robot left the costmap

/// Short upper-case name of an outcome code ("NO_PATH_FOUND"), "UNKNOWN_<n>" otherwise.
inline std::string name(std::uint32_t code)
{
  switch (code)
  {
    case SUCCESS: return "SUCCESS";
    case PLAN_FAILURE: return "PLAN_FAILURE";
    case PLAN_CANCELED: return "PLAN_CANCELED";
    case INVALID_START: return "INVALID_START";
    case INVALID_GOAL: return "INVALID_GOAL";
    case NO_PATH_FOUND: return "NO_PATH_FOUND";
    case PLAN_PAT_EXCEEDED: return "PLAN_PAT_EXCEEDED";
    case EMPTY_PATH: return "EMPTY_PATH";
    case PLAN_TF_ERROR: return "PLAN_TF_ERROR";
    case PLAN_NOT_INITIALIZED: return "PLAN_NOT_INITIALIZED";
    case PLAN_INVALID_PLUGIN: return "PLAN_INVALID_PLUGIN";
    case PLAN_INTERNAL_ERROR: return "PLAN_INTERNAL_ERROR";
    case PLAN_OUT_OF_MAP: return "PLAN_OUT_OF_MAP";
    case PLAN_MAP_ERROR: return "PLAN_MAP_ERROR";
    case CONTROL_FAILURE: return "CONTROL_FAILURE";
    case CONTROL_CANCELED: return "CONTROL_CANCELED";
    case NO_VALID_CMD: return "NO_VALID_CMD";
    case CONTROL_PAT_EXCEEDED: return "CONTROL_PAT_EXCEEDED";
    case COLLISION: return "COLLISION";
    case ROBOT_STUCK: return "ROBOT_STUCK";
    case INVALID_PATH: return "INVALID_PATH";
    case CONTROL_TF_ERROR: return "CONTROL_TF_ERROR";
    case CONTROL_NOT_INITIALIZED: return "CONTROL_NOT_INITIALIZED";
    case CONTROL_INVALID_PLUGIN: return "CONTROL_INVALID_PLUGIN";
    case CONTROL_INTERNAL_ERROR: return "CONTROL_INTERNAL_ERROR";
    case CONTROL_OUT_OF_MAP: return "CONTROL_OUT_OF_MAP";
    default: return "UNKNOWN_" + std::to_string(code);
  }
}

/// True for the planner range [50, 100) of failure codes.
inline bool isPlannerFailure(std::uint32_t code) { return code >= 50 && code < 100; }

}  // namespace outcome
}  // namespace e2map
