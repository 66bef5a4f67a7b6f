#pragma once
// Grid geometry of an E2Map (Kim et al., "E2Map: Experience-and-Emotion Map for
// Self-Reflective Robot Navigation with Language Models", 2024): resolution, origin,
// size, world <-> cell conversion. Conventions (fixed for the whole stack):
// cell (ix, iy) = (0, 0) is the cell at the map origin (bottom-left corner in the map
// frame), linear index = iy * width + ix, row-major like nav_msgs/OccupancyGrid.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace e2map
{

/// The stack's one rectangle of cells, half-open: [min_x, max_x) x [min_y, max_y). Empty when
/// max <= min on either axis. Used for dirty windows (layered costmap), changed windows
/// (emotion field, OccupancyGridUpdate via fromSize/width/height) and clipping.
struct CellWindow
{
  int min_x = 0;  ///< first column [cells]
  int min_y = 0;  ///< first row [cells]
  int max_x = 0;  ///< one past the last column [cells]
  int max_y = 0;  ///< one past the last row [cells]

  /// The window of `width` x `height` cells whose first cell is (x0, y0) (OccupancyGridUpdate order).
  static CellWindow fromSize(int x0, int y0, int width, int height)
  {
    return CellWindow{x0, y0, x0 + width, y0 + height};
  }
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
  /// True when the two windows share at least one cell.
  bool intersects(const CellWindow& o) const
  {
    return !empty() && !o.empty() && min_x < o.max_x && o.min_x < max_x && min_y < o.max_y && o.min_y < max_y;
  }
  /// Grow to the smallest window holding both this one and `other` (an empty one is ignored).
  void merge(const CellWindow& other);
  /// The smallest window holding both (an empty window is neutral).
  CellWindow merged(const CellWindow& other) const;
  /// The intersection of the two windows (empty, all zero, when they do not overlap).
  CellWindow clipped(const CellWindow& other) const;
  /// This window grown by `cells` on every side (not clipped).
  CellWindow grown(int cells) const { return CellWindow{min_x - cells, min_y - cells, max_x + cells, max_y + cells}; }
  /// Equality of the four limits.
  bool operator==(const CellWindow& o) const
  {
    return min_x == o.min_x && min_y == o.min_y && max_x == o.max_x && max_y == o.max_y;
  }
  bool operator!=(const CellWindow& o) const { return !(*this == o); }
};

/// Resolution, origin and size of a 2-D grid in the map frame (yaw of the origin is 0).
class GridGeometry
{
public:
  GridGeometry() = default;
  /// resolution [m/cell], origin [m] = corner of cell (0,0), width/height [cells].
  GridGeometry(double resolution, double origin_x, double origin_y, int width, int height);

  double resolution() const { return resolution_; }  ///< [m/cell]
  double originX() const { return origin_x_; }       ///< x of cell (0,0)'s outer corner [m]
  double originY() const { return origin_y_; }       ///< y of cell (0,0)'s outer corner [m]
  int width() const { return width_; }               ///< cells along x
  int height() const { return height_; }             ///< cells along y
  /// Number of cells (width * height).
  std::size_t size() const { return static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_); }
  /// The whole grid as a window.
  CellWindow fullWindow() const { return CellWindow{0, 0, width_, height_}; }

  /// "" if the geometry is usable, else the reason (non-finite or non-positive
  /// resolution, non-finite origin, non-positive or too large size).
  std::string validate() const;

  /// Cell containing world point (wx, wy) [m]; false (ix, iy untouched) if the point is
  /// not finite or outside the grid.
  bool worldToCell(double wx, double wy, int& ix, int& iy) const;
  /// Continuous cell coordinates of a world point [cells] (cell centres at k + 0.5).
  void worldToGrid(double wx, double wy, double& gx, double& gy) const;
  /// World coordinates [m] of the centre of cell (ix, iy).
  void cellToWorld(int ix, int iy, double& wx, double& wy) const;
  /// True if (ix, iy) is a cell of the grid.
  bool isInside(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < width_ && iy < height_; }
  /// Linear index iy * width + ix (no bounds check).
  std::size_t index(int ix, int iy) const
  {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(ix);
  }
  /// Inverse of index().
  void cellOf(std::size_t index, int& ix, int& iy) const
  {
    ix = static_cast<int>(index % static_cast<std::size_t>(width_));
    iy = static_cast<int>(index / static_cast<std::size_t>(width_));
  }
  /// Window clipped to the grid.
  CellWindow clip(const CellWindow& w) const { return w.clipped(fullWindow()); }

  /// Same resolution, origin and size (exact comparison).
  bool operator==(const GridGeometry& o) const
  {
    return resolution_ == o.resolution_ && origin_x_ == o.origin_x_ && origin_y_ == o.origin_y_ && width_ == o.width_ &&
           height_ == o.height_;
  }
  bool operator!=(const GridGeometry& o) const { return !(*this == o); }

private:
  double resolution_ = 0.05;
  double origin_x_ = 0.0;
  double origin_y_ = 0.0;
  int width_ = 0;
  int height_ = 0;
};

/// Position of `cell_index` in a strictly ascending list of linear cell indices (the cell
/// lists of the emotion and feature layers), or -1 when it is not in the list. O(log n).
long findSortedCell(const std::vector<int32_t>& sorted_cells, std::size_t cell_index);

}  // namespace e2map
