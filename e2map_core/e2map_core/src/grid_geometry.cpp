#include <e2map_core/grid_geometry.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace e2map
{

void CellWindow::merge(const CellWindow& other)
{
  *this = merged(other);
}

CellWindow CellWindow::merged(const CellWindow& other) const
{
  if (other.empty())
    return *this;
  if (empty())
    return other;
  return CellWindow{std::min(min_x, other.min_x), std::min(min_y, other.min_y), std::max(max_x, other.max_x),
                    std::max(max_y, other.max_y)};
}

CellWindow CellWindow::clipped(const CellWindow& other) const
{
  const CellWindow w{std::max(min_x, other.min_x), std::max(min_y, other.min_y), std::min(max_x, other.max_x),
                     std::min(max_y, other.max_y)};
  if (empty() || other.empty() || w.empty())
    return CellWindow{};
  return w;
}

GridGeometry::GridGeometry(double resolution, double origin_x, double origin_y, int width, int height)
  : resolution_(resolution), origin_x_(origin_x), origin_y_(origin_y), width_(width), height_(height)
{
}

std::string GridGeometry::validate() const
{
  std::ostringstream os;
  if (!std::isfinite(resolution_) || resolution_ <= 0.0)
    os << "resolution must be finite and > 0 (got " << resolution_ << ")";
  else if (!std::isfinite(origin_x_) || !std::isfinite(origin_y_))
    os << "origin must be finite (got " << origin_x_ << ", " << origin_y_ << ")";
  else if (width_ <= 0 || height_ <= 0)
    os << "size must be > 0 (got " << width_ << " x " << height_ << ")";
  else if (static_cast<double>(width_) * static_cast<double>(height_) > 2147483647.0)
    os << "grid too large (" << width_ << " x " << height_ << " cells, the limit is 2^31 - 1)";
  return os.str();
}

bool GridGeometry::worldToCell(double wx, double wy, int& ix, int& iy) const
{
  if (!std::isfinite(wx) || !std::isfinite(wy))
    return false;
  double gx = 0.0, gy = 0.0;
  worldToGrid(wx, wy, gx, gy);
  if (gx < 0.0 || gy < 0.0 || gx >= width_ || gy >= height_)
    return false;
  ix = std::min(static_cast<int>(gx), width_ - 1);
  iy = std::min(static_cast<int>(gy), height_ - 1);
  return true;
}

void GridGeometry::worldToGrid(double wx, double wy, double& gx, double& gy) const
{
  gx = (wx - origin_x_) / resolution_;
  gy = (wy - origin_y_) / resolution_;
}

void GridGeometry::cellToWorld(int ix, int iy, double& wx, double& wy) const
{
  wx = origin_x_ + (ix + 0.5) * resolution_;
  wy = origin_y_ + (iy + 0.5) * resolution_;
}

long findSortedCell(const std::vector<int32_t>& sorted_cells, std::size_t cell_index)
{
  auto it = std::lower_bound(sorted_cells.begin(), sorted_cells.end(), static_cast<int64_t>(cell_index),
                             [](int32_t a, int64_t b) { return static_cast<int64_t>(a) < b; });
  if (it == sorted_cells.end() || static_cast<std::size_t>(*it) != cell_index)
    return -1;
  return static_cast<long>(it - sorted_cells.begin());
}

}  // namespace e2map
