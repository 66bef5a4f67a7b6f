#include "e2map_planner/mppi/critic_factory.hpp"

#include "e2map_planner/mppi/critics.hpp"

namespace e2map
{
namespace mppi
{

std::vector<std::string> availableCriticTypes()
{
  return {"ConstraintCritic", "CostMapCritic",   "GoalCritic",      "GoalAngleCritic",
          "PathFollowCritic", "PathAlignCritic", "PathAngleCritic", "PreferForwardCritic"};
}

std::shared_ptr<Critic> createCritic(const std::string& type)
{
  std::string key = type;
  const std::string prefix = "e2map_mppi/";
  if (key.compare(0, prefix.size(), prefix) == 0)
  {
    key = key.substr(prefix.size());
  }
  if (key == "ConstraintCritic")
    return std::make_shared<ConstraintCritic>();
  if (key == "CostMapCritic")
    return std::make_shared<CostMapCritic>();
  if (key == "GoalCritic")
    return std::make_shared<GoalCritic>();
  if (key == "GoalAngleCritic")
    return std::make_shared<GoalAngleCritic>();
  if (key == "PathFollowCritic")
    return std::make_shared<PathFollowCritic>();
  if (key == "PathAlignCritic")
    return std::make_shared<PathAlignCritic>();
  if (key == "PathAngleCritic")
    return std::make_shared<PathAngleCritic>();
  if (key == "PreferForwardCritic")
    return std::make_shared<PreferForwardCritic>();
  return nullptr;
}

std::vector<std::shared_ptr<Critic>> defaultCritics()
{
  std::vector<std::shared_ptr<Critic>> critics;
  for (const char* type : {"ConstraintCritic", "CostMapCritic", "GoalCritic", "GoalAngleCritic", "PathAlignCritic",
                           "PathFollowCritic", "PathAngleCritic", "PreferForwardCritic"})
  {
    critics.push_back(createCritic(type));
  }
  return critics;
}

}  // namespace mppi
}  // namespace e2map
