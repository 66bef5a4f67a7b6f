#pragma once
// Inflation of lethal cells (ROS-free core of the inflation layer). The rule, the same
// decay and the same reach as costmap_2d's inflation layer (Lu et al., IROS 2014):
//
//   d = Euclidean distance (metres) between the centres of a cell and of the nearest
//       lethal cell (kLethalObstacle) of the master grid, R = ceil(r_inflation / resolution)
//       the reach in cells (costmap_2d's cellDistance: a cell up to R cells away gets a cost,
//       e.g. 0.60 m on a 0.10 m grid with r_inflation = 0.55 m),
//   cost(d) = 254 (lethal)                                    if d == 0
//           = 253 (inscribed)                                 if 0 < d <= r_inscribed
//           = floor(252 * exp(-k * (d - r_inscribed)))        if r_inscribed < d <= R * resolution
//           = 0 (nothing written)                             otherwise
//
// with k = cost_scaling_factor (1/m). The value is combined with the master by maximum;
// a kNoInformation master cell is replaced only by 253/254, or by any cost > 0 with
// inflate_unknown (costmap_2d's inflate_unknown).
//
// Incremental use: a change of lethal cells in a window W changes costs only in W grown by
// the inflation radius, and the cost of a cell in W depends only on lethal cells within the
// inflation radius of it; inflate(master, W) therefore reads lethal cells in W grown by
// cellRadius() and writes only W. Since the nearest lethal cell of a free cell always has a
// free 4-neighbour, only such "boundary" lethal cells are stamped.

#include <cstdint>
#include <string>
#include <vector>

#include "e2map_core/costmap/costmap_2d.hpp"

namespace e2map
{
namespace costmap
{
/// Parameters of the inflation rule.
struct InflationConfig
{
  double inflation_radius = 0.55;     ///< m, no cost beyond this distance
  double cost_scaling_factor = 10.0;  ///< 1/m, exponential decay rate k
  double inscribed_radius = 0.18;     ///< m, footprint inscribed radius (from the costmap's footprint)
  bool inflate_unknown = false;       ///< unknown master cells take any inflated cost (else only 253/254)
};

class Inflator
{
public:
  /// Check and apply a configuration for a grid of `resolution` metres per cell; returns
  /// false (keeping the previous configuration) with a message on bad values (non-finite,
  /// negative, inflation radius below the inscribed radius is allowed: then only 253/254).
  bool configure(const InflationConfig& config, double resolution, std::string& error);

  /// The active configuration.
  const InflationConfig& config() const { return config_; }
  /// The reach in whole cells: ceil(inflation_radius / resolution), at least the inscribed radius.
  int cellRadius() const { return cell_radius_; }
  /// The cost of the rule above at a distance of `distance` metres (0 beyond the reach).
  std::uint8_t costAtDistance(double distance) const;

  /// Write the inflated costs into `master` inside `window` (clipped), reading lethal
  /// cells up to cellRadius() cells outside it.
  void inflate(Costmap2D& master, const CellWindow& window);

private:
  InflationConfig config_;
  double resolution_ = 0.05;
  int cell_radius_ = 0;
  std::vector<std::uint8_t> kernel_;   // (2R+1)^2 costs by cell offset
  std::vector<std::uint8_t> stamped_;  // scratch: max-composed costs of the window
};

}  // namespace costmap
}  // namespace e2map
