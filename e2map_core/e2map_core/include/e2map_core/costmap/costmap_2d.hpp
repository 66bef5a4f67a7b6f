#pragma once
// ROS-free 2-D cost grid (geometry + uint8 array + world/map conversion + window
// operations), in the shape of costmap_2d's Costmap2D (Lu, Hershberger and Smart,
// "Layered Costmaps for Context-Sensitive Navigation", IROS 2014) but with signed cell
// indices and half-open cell windows (e2map::CellWindow). Its geometry is the stack's one
// GridGeometry; the planners (e2map_planner) and the MPPI controller read this grid directly.
//
// Conventions (shared by the whole E2Map stack):
//  - cell (ix, iy), (0, 0) at the map origin (the lower-left corner of cell (0, 0)),
//    linear index iy * size_x + ix (nav_msgs/OccupancyGrid order);
//  - values follow cost_values.hpp (0 free ... 254 lethal, 255 unknown).

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "e2map_core/costmap/cost_values.hpp"
#include "e2map_core/grid_geometry.hpp"

namespace e2map
{
namespace costmap
{
/// An axis-aligned box in world coordinates (metres, the costmap's global frame),
/// used by the layers' updateBounds to grow the dirty region. Starts empty
/// (min = +inf, max = -inf).
struct Bounds
{
  double min_x = std::numeric_limits<double>::infinity();   ///< m
  double min_y = std::numeric_limits<double>::infinity();   ///< m
  double max_x = -std::numeric_limits<double>::infinity();  ///< m
  double max_y = -std::numeric_limits<double>::infinity();  ///< m

  /// True when nothing has been added.
  bool empty() const { return !(max_x >= min_x && max_y >= min_y); }
  /// Grow to include the point (x, y) in metres.
  void expand(double x, double y);
  /// Grow to include another box (an empty one changes nothing).
  void expand(const Bounds& other);
  /// A box that covers every map ("everything is dirty").
  static Bounds infinite();
};

/// The grid itself: a GridGeometry plus one uint8 cost per cell. Copyable; no ROS.
class Costmap2D
{
public:
  /// An empty 0 x 0 grid (resolution 0.05 m, origin 0).
  Costmap2D() = default;
  /// A size_x x size_y grid of `resolution` metres per cell whose cell (0, 0) has its
  /// lower-left corner at (origin_x, origin_y), every cell set to `default_value`.
  Costmap2D(int size_x, int size_y, double resolution, double origin_x, double origin_y,
            std::uint8_t default_value = kFreeSpace);

  /// Change the geometry; every cell is set to the default value. Negative sizes are
  /// treated as 0; a non-positive or non-finite resolution keeps the old one.
  void resize(int size_x, int size_y, double resolution, double origin_x, double origin_y);
  /// Set every cell to the default value.
  void resetMap();
  /// Move the grid to a new origin (metres), snapped to whole cells of the old one as costmap_2d
  /// does (the cell offset is truncated toward zero); cells of the overlap keep their value, the
  /// others get the default value. Size and resolution stay.
  void updateOrigin(double new_origin_x, double new_origin_y);
  /// Set every cell of `window` (clipped to the grid) to `value`.
  void resetWindow(const CellWindow& window, std::uint8_t value);
  /// Set every cell of `window` (clipped) to the default value.
  void resetWindow(const CellWindow& window) { resetWindow(window, default_value_); }
  /// Copy the cells of `window` from `source`, which must have the same size; returns
  /// false (and copies nothing) otherwise.
  bool copyWindowFrom(const Costmap2D& source, const CellWindow& window);

  /// Resolution, origin and size of the grid.
  const GridGeometry& geometry() const { return geometry_; }
  /// Columns (cells).
  int sizeX() const { return geometry_.width(); }
  /// Rows (cells).
  int sizeY() const { return geometry_.height(); }
  /// Metres per cell.
  double resolution() const { return geometry_.resolution(); }
  /// World x of the lower-left corner of cell (0, 0), metres.
  double originX() const { return geometry_.originX(); }
  /// World y of the lower-left corner of cell (0, 0), metres.
  double originY() const { return geometry_.originY(); }
  /// Width in metres.
  double sizeInMetersX() const { return sizeX() * resolution(); }
  /// Height in metres.
  double sizeInMetersY() const { return sizeY() * resolution(); }
  /// Value given to cells by resize / reset.
  std::uint8_t defaultValue() const { return default_value_; }
  /// Change the value given to cells by resize / reset (existing cells are kept).
  void setDefaultValue(std::uint8_t value) { default_value_ = value; }
  /// True when both grids have the same size, resolution and origin (1e-9 tolerance).
  bool sameGeometry(const Costmap2D& other) const;
  /// The whole grid as a window.
  CellWindow fullWindow() const { return geometry_.fullWindow(); }
  /// `window` clipped to the grid.
  CellWindow clip(const CellWindow& window) const { return geometry_.clip(window); }

  /// True when (ix, iy) is a cell of the grid.
  bool inside(int ix, int iy) const { return geometry_.isInside(ix, iy); }
  /// Linear index iy * size_x + ix (no bounds check).
  std::size_t index(int ix, int iy) const { return geometry_.index(ix, iy); }
  /// Cell of a linear index (no bounds check).
  void indexToCells(std::size_t index, int& ix, int& iy) const { geometry_.cellOf(index, ix, iy); }
  /// Cost of cell (ix, iy) (no bounds check).
  std::uint8_t cost(int ix, int iy) const { return data_[index(ix, iy)]; }
  /// Set the cost of cell (ix, iy) (no bounds check).
  void setCost(int ix, int iy, std::uint8_t value) { data_[index(ix, iy)] = value; }
  /// Row-major cell array, size_x * size_y values.
  const std::uint8_t* data() const { return data_.data(); }
  /// Row-major cell array, size_x * size_y values (writable).
  std::uint8_t* data() { return data_.data(); }
  /// The cell array as a vector.
  const std::vector<std::uint8_t>& cells() const { return data_; }

  /// Cell holding the world point (wx, wy) in metres; false (outputs untouched) when the
  /// point is outside the grid or not finite.
  bool worldToMap(double wx, double wy, int& ix, int& iy) const { return geometry_.worldToCell(wx, wy, ix, iy); }
  /// Cost of the cell holding the world point (wx, wy); `outside` when it is off the grid.
  std::uint8_t costAt(double wx, double wy, std::uint8_t outside = kNoInformation) const;
  /// Cell holding (wx, wy) even outside the grid (floor of the cell coordinate).
  void worldToMapNoBounds(double wx, double wy, int& ix, int& iy) const;
  /// Like worldToMapNoBounds, then clamped into the grid.
  void worldToMapEnforceBounds(double wx, double wy, int& ix, int& iy) const;
  /// World coordinates (metres) of the centre of cell (ix, iy).
  void mapToWorld(int ix, int iy, double& wx, double& wy) const { geometry_.cellToWorld(ix, iy, wx, wy); }

  /// The cells touched by a world box: every cell whose area overlaps the box, clipped to
  /// the grid. A box whose edges lie on cell edges gives exactly those cells (a 1e-6 cell
  /// tolerance absorbs rounding), so a layer that reports a window's exact world box
  /// marks exactly that window dirty.
  CellWindow boundsToWindow(const Bounds& bounds) const;
  /// The world box (metres) covered by the cells of a window.
  Bounds windowToBounds(const CellWindow& window) const;
  /// A world distance in whole cells, rounded up (0 for non-positive distances).
  int cellDistance(double world_distance) const;

private:
  GridGeometry geometry_;  // 0 x 0 cells of 0.05 m at the origin until resized
  std::uint8_t default_value_ = kFreeSpace;
  std::vector<std::uint8_t> data_;
};

}  // namespace costmap
}  // namespace e2map
