#pragma once
// A layer that keeps its own grid of the master's geometry and combines it into the master
// with one of the usual rules (costmap_2d's CostmapLayer has the same role). ROS-free.

#include "e2map_core/costmap/costmap_2d.hpp"
#include "e2map_core/costmap/layer.hpp"

namespace e2map
{
namespace costmap
{
/// How a GridLayer writes its cells into the master grid.
enum class CombinationMethod
{
  kOverwrite = 0,  ///< copy every cell except kNoInformation
  kMaximum = 1,    ///< master = max(master, layer), layer kNoInformation skipped; a master kNoInformation is replaced
  kTrueOverwrite = 2,  ///< copy every cell, kNoInformation included
};

class GridLayer : public Layer
{
public:
  /// Re-size the own grid to the master's geometry (every cell set to the default value).
  void matchSize() override;

  /// The layer's own grid (same geometry as the master).
  const Costmap2D& grid() const { return grid_; }

protected:
  /// Combine the own grid into `master` inside `window` with `method`.
  void combine(Costmap2D& master, const CellWindow& window, CombinationMethod method) const;

  /// Grow `bounds` by the world box of cell (ix, iy).
  void touchCell(int ix, int iy, Bounds& bounds) const;
  /// Grow `bounds` by the world box of `window`.
  void touchWindow(const CellWindow& window, Bounds& bounds) const;

  Costmap2D grid_;  ///< the layer's own costs, master geometry
};

}  // namespace costmap
}  // namespace e2map
