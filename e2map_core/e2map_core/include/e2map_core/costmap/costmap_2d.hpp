#pragma once
// ROS-free 2-D cost grid (geometry + uint8 array + world/map conversion + window
// operations), in the shape of costmap_2d's Costmap2D (Lu, Hershberger and Smart,
// "Layered Costmaps for Context-Sensitive Navigation", IROS 2014) but with signed cell
// indices and half-open cell windows.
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

namespace e2map
{
namespace costmap
{
/// A rectangle of cells, half-open: [min_x, max_x) x [min_y, max_y). Empty when
/// max <= min on either axis.
struct CellWindow
{
  int min_x = 0;  ///< first column (cells)
  int min_y = 0;  ///< first row (cells)
  int max_x = 0;  ///< one past the last column (cells)
  int max_y = 0;  ///< one past the last row (cells)

  /// True when the window holds no cell.
  bool empty() const { return max_x <= min_x || max_y <= min_y; }
  /// Number of columns (0 when empty).
  int width() const { return empty() ? 0 : max_x - min_x; }
  /// Number of rows (0 when empty).
  int height() const { return empty() ? 0 : max_y - min_y; }
  /// Number of cells (0 when empty).
  std::size_t area() const { return static_cast<std::size_t>(width()) * static_cast<std::size_t>(height()); }
  /// True when cell (ix, iy) lies inside.
  bool contains(int ix, int iy) const { return ix >= min_x && ix < max_x && iy >= min_y && iy < max_y; }
  /// Smallest window holding both this one and `other` (an empty one is ignored).
  void merge(const CellWindow& other);
  /// This window grown by `cells` on every side (not clipped).
  CellWindow grown(int cells) const;
  /// This window clipped to [0, size_x) x [0, size_y).
  CellWindow clipped(int size_x, int size_y) const;
  /// Equality of the four limits.
  bool operator==(const CellWindow& o) const
  {
    return min_x == o.min_x && min_y == o.min_y && max_x == o.max_x && max_y == o.max_y;
  }
  bool operator!=(const CellWindow& o) const { return !(*this == o); }
};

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

/// The grid itself. Copyable; no ROS.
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
  /// Set every cell of `window` (clipped to the grid) to `value`.
  void resetWindow(const CellWindow& window, std::uint8_t value);
  /// Set every cell of `window` (clipped) to the default value.
  void resetWindow(const CellWindow& window) { resetWindow(window, default_value_); }
  /// Copy the cells of `window` from `source`, which must have the same size; returns
  /// false (and copies nothing) otherwise.
  bool copyWindowFrom(const Costmap2D& source, const CellWindow& window);

  /// Columns (cells).
  int sizeX() const { return size_x_; }
  /// Rows (cells).
  int sizeY() const { return size_y_; }
  /// Metres per cell.
  double resolution() const { return resolution_; }
  /// World x of the lower-left corner of cell (0, 0), metres.
  double originX() const { return origin_x_; }
  /// World y of the lower-left corner of cell (0, 0), metres.
  double originY() const { return origin_y_; }
  /// Width in metres.
  double sizeInMetersX() const { return size_x_ * resolution_; }
  /// Height in metres.
  double sizeInMetersY() const { return size_y_ * resolution_; }
  /// Value given to cells by resize / reset.
  std::uint8_t defaultValue() const { return default_value_; }
  /// Change the value given to cells by resize / reset (existing cells are kept).
  void setDefaultValue(std::uint8_t value) { default_value_ = value; }
  /// True when both grids have the same size, resolution and origin (1e-9 tolerance).
  bool sameGeometry(const Costmap2D& other) const;
  /// The whole grid as a window.
  CellWindow fullWindow() const { return CellWindow{ 0, 0, size_x_, size_y_ }; }

  /// True when (ix, iy) is a cell of the grid.
  bool inside(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < size_x_ && iy < size_y_; }
  /// Linear index iy * size_x + ix (no bounds check).
  std::size_t index(int ix, int iy) const
  {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(size_x_) + static_cast<std::size_t>(ix);
  }
  /// Cell of a linear index (no bounds check).
  void indexToCells(std::size_t index, int& ix, int& iy) const
  {
    iy = static_cast<int>(index / static_cast<std::size_t>(size_x_));
    ix = static_cast<int>(index % static_cast<std::size_t>(size_x_));
  }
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
  bool worldToMap(double wx, double wy, int& ix, int& iy) const;
  /// Cell holding (wx, wy) even outside the grid (floor of the cell coordinate).
  void worldToMapNoBounds(double wx, double wy, int& ix, int& iy) const;
  /// Like worldToMapNoBounds, then clamped into the grid.
  void worldToMapEnforceBounds(double wx, double wy, int& ix, int& iy) const;
  /// World coordinates (metres) of the centre of cell (ix, iy).
  void mapToWorld(int ix, int iy, double& wx, double& wy) const;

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
  int size_x_ = 0;
  int size_y_ = 0;
  double resolution_ = 0.05;
  double origin_x_ = 0.0;
  double origin_y_ = 0.0;
  std::uint8_t default_value_ = kFreeSpace;
  std::vector<std::uint8_t> data_;
};

}  // namespace costmap
}  // namespace e2map
