#include "e2map_planner/outcome.hpp"

#include <cctype>

namespace e2map
{

std::string mbfName(Outcome code)
{
  switch (code)
  {
    case Outcome::kOk:
      return "SUCCESS";
    case Outcome::kPlanFailure:
      return "PLAN_FAILURE";
    case Outcome::kPlanCanceled:
      return "PLAN_CANCELED";
    case Outcome::kInvalidStart:
      return "INVALID_START";
    case Outcome::kInvalidGoal:
      return "INVALID_GOAL";
    case Outcome::kNoPathFound:
      return "NO_PATH_FOUND";
    case Outcome::kPlanPatExceeded:
      return "PLAN_PAT_EXCEEDED";
    case Outcome::kEmptyPath:
      return "EMPTY_PATH";
    case Outcome::kPlanTfError:
      return "PLAN_TF_ERROR";
    case Outcome::kPlanNotInitialized:
      return "PLAN_NOT_INITIALIZED";
    case Outcome::kPlanInvalidPlugin:
      return "PLAN_INVALID_PLUGIN";
    case Outcome::kPlanInternalError:
      return "PLAN_INTERNAL_ERROR";
    case Outcome::kPlanOutOfMap:
      return "PLAN_OUT_OF_MAP";
    case Outcome::kPlanMapError:
      return "PLAN_MAP_ERROR";
    case Outcome::kControlFailure:
      return "CONTROL_FAILURE";
    case Outcome::kControlCanceled:
      return "CONTROL_CANCELED";
    case Outcome::kNoValidCmd:
      return "NO_VALID_CMD";
    case Outcome::kControlPatExceeded:
      return "CONTROL_PAT_EXCEEDED";
    case Outcome::kCollision:
      return "COLLISION";
    case Outcome::kRobotStuck:
      return "ROBOT_STUCK";
    case Outcome::kInvalidPath:
      return "INVALID_PATH";
    case Outcome::kControlTfError:
      return "CONTROL_TF_ERROR";
    case Outcome::kControlNotInitialized:
      return "CONTROL_NOT_INITIALIZED";
    case Outcome::kControlInvalidPlugin:
      return "CONTROL_INVALID_PLUGIN";
    case Outcome::kControlInternalError:
      return "CONTROL_INTERNAL_ERROR";
    case Outcome::kControlOutOfMap:
      return "CONTROL_OUT_OF_MAP";
  }
  return "UNKNOWN_" + std::to_string(toNumber(code));
}

std::string toString(Outcome code)
{
  if (code == Outcome::kOk)
  {
    return "ok";
  }
  std::string name = mbfName(code);
  for (char& c : name)
  {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return name;
}

}  // namespace e2map
