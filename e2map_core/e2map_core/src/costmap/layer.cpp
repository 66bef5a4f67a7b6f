#include "e2map_core/costmap/layer.hpp"

#include "e2map_core/costmap/layered_costmap.hpp"

namespace e2map
{
namespace costmap
{
void Layer::initialize(LayeredCostmap* parent, const std::string& name, const std::string& ns, tf2_ros::Buffer* tf)
{
  layered_costmap_ = parent;
  name_ = name;
  ns_ = ns;
  tf_ = tf;
  onInitialize();
  if (layered_costmap_ != nullptr && layered_costmap_->isSizeSet())
  {
    matchSize();
  }
}

void Layer::setEnabled(bool enabled)
{
  if (enabled_.exchange(enabled) != enabled)
  {
    enabled_changed_ = true;
  }
}

bool Layer::takeEnabledChange()
{
  return enabled_changed_.exchange(false);
}

}  // namespace costmap
}  // namespace e2map
