#pragma once
// Inflation layer (plugin "e2map_core/InflationLayer"): inflates the lethal cells of the
// master grid with the exponential decay of inflation.hpp, incrementally on the dirty window
// grown by the inflation radius (costmap_2d's inflation layer does the same). It must come
// after the layers that produce obstacles. Parameters: e2map_core/README.md.

#include <memory>
#include <mutex>

#include <dynamic_reconfigure/server.h>
#include <ros/ros.h>

#include "e2map_core/costmap/inflation.hpp"
#include "e2map_core/costmap/layer.hpp"
#include "e2map_core_ros/InflationLayerConfig.h"

namespace e2map
{
namespace costmap
{
class InflationLayer : public Layer
{
public:
  InflationLayer() = default;
  ~InflationLayer() override;

  /// Grow the bounds by the inflation radius (everything after a parameter, footprint or
  /// geometry change).
  void updateBounds(double robot_x, double robot_y, double robot_yaw, Bounds& bounds) override;
  /// Inflate the master inside the window.
  void updateCosts(Costmap2D& master, const CellWindow& window) override;
  /// Recompute the cost table for the new resolution.
  void matchSize() override;
  /// Take the new inscribed radius of the footprint.
  void onFootprintChanged() override;
  /// Redraw everything at the next cycle.
  void reset() override;
  /// Always current (it has no data of its own).
  bool isCurrent() const override { return true; }

  /// Set the rule's parameters (the inscribed radius is taken from the footprint); false
  /// with a message on bad values (nothing changes then).
  bool setParameters(double inflation_radius, double cost_scaling_factor, std::string& error);

protected:
  void onInitialize() override;

private:
  void reconfigure(e2map_core_ros::InflationLayerConfig& config, uint32_t level);
  bool applyConfig(std::string& error);

  std::mutex mutex_;
  Inflator inflator_;
  InflationConfig config_;
  bool need_full_ = true;
  std::unique_ptr<dynamic_reconfigure::Server<e2map_core_ros::InflationLayerConfig>> dsrv_;
};

}  // namespace costmap
}  // namespace e2map
