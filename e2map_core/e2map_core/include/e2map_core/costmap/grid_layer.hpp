#pragma once
// A layer that keeps its own grid of the master's geometry and combines it into the master
// with one of the usual rules (costmap_2d's CostmapLayer has the same role). ROS-free.

#include <string>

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
  kAddition = 3,       ///< master + layer capped at 252 (a master kNoInformation takes the layer's), layer 255 skipped
  kNothing = 4,        ///< write nothing (the layer only collects; costmap_2d's "Nothing", 99)
};

/// The layer parameter combination_method (costmap_2d's values: 0 overwrite, 1 maximum, 99
/// nothing; and ours: 2 addition, costmap_2d's CostmapLayer::updateWithAddition). False with the
/// reason for any other value.
bool combinationFromParameter(int value, CombinationMethod& method, std::string& error);

class GridLayer : public Layer
{
public:
  /// Re-size the own grid to the master's geometry (every cell set to the default value).
  void matchSize() override;
  /// Move the own grid with the master's origin (rolling window), keeping the overlap.
  void onOriginChanged() override;

  /// The layer's own grid (same geometry as the master).
  const Costmap2D& grid() const { return grid_; }

protected:
  /// Combine the own grid into `master` inside `window` with `method`. With
  /// `unknown_as_free`, own kNoInformation cells count as kFreeSpace (a layer that does not
  /// track unknown space: costmap_2d's obstacle layer with track_unknown_space false).
  void combine(Costmap2D& master, const CellWindow& window, CombinationMethod method,
               bool unknown_as_free = false) const;

  /// Grow `bounds` by the world box of cell (ix, iy).
  void touchCell(int ix, int iy, Bounds& bounds) const;
  /// Grow `bounds` by the world box of `window`.
  void touchWindow(const CellWindow& window, Bounds& bounds) const;

  Costmap2D grid_;  ///< the layer's own costs, master geometry
};

}  // namespace costmap
}  // namespace e2map
