#include "e2map_core/costmap/costmap_2d.hpp"

#include <algorithm>
#include <cmath>

namespace e2map
{
namespace costmap
{
namespace
{
// Tolerance (in cells) for world boxes whose edges fall on cell edges.
constexpr double kEdgeTolerance = 1e-6;
}  // namespace

void CellWindow::merge(const CellWindow& other)
{
  if (other.empty())
  {
    return;
  }
  if (empty())
  {
    *this = other;
    return;
  }
  min_x = std::min(min_x, other.min_x);
  min_y = std::min(min_y, other.min_y);
  max_x = std::max(max_x, other.max_x);
  max_y = std::max(max_y, other.max_y);
}

CellWindow CellWindow::grown(int cells) const
{
  return CellWindow{ min_x - cells, min_y - cells, max_x + cells, max_y + cells };
}

CellWindow CellWindow::clipped(int size_x, int size_y) const
{
  CellWindow w{ std::max(min_x, 0), std::max(min_y, 0), std::min(max_x, size_x), std::min(max_y, size_y) };
  if (w.empty())
  {
    return CellWindow{};
  }
  return w;
}

void Bounds::expand(double x, double y)
{
  min_x = std::min(min_x, x);
  min_y = std::min(min_y, y);
  max_x = std::max(max_x, x);
  max_y = std::max(max_y, y);
}

void Bounds::expand(const Bounds& other)
{
  if (other.empty())
  {
    return;
  }
  expand(other.min_x, other.min_y);
  expand(other.max_x, other.max_y);
}

Bounds Bounds::infinite()
{
  Bounds b;
  b.min_x = -std::numeric_limits<double>::infinity();
  b.min_y = -std::numeric_limits<double>::infinity();
  b.max_x = std::numeric_limits<double>::infinity();
  b.max_y = std::numeric_limits<double>::infinity();
  return b;
}

Costmap2D::Costmap2D(int size_x, int size_y, double resolution, double origin_x, double origin_y,
                     std::uint8_t default_value)
  : default_value_(default_value)
{
  resize(size_x, size_y, resolution, origin_x, origin_y);
}

void Costmap2D::resize(int size_x, int size_y, double resolution, double origin_x, double origin_y)
{
  size_x_ = std::max(size_x, 0);
  size_y_ = std::max(size_y, 0);
  if (std::isfinite(resolution) && resolution > 0.0)
  {
    resolution_ = resolution;
  }
  if (std::isfinite(origin_x) && std::isfinite(origin_y))
  {
    origin_x_ = origin_x;
    origin_y_ = origin_y;
  }
  data_.assign(static_cast<std::size_t>(size_x_) * static_cast<std::size_t>(size_y_), default_value_);
}

void Costmap2D::resetMap()
{
  std::fill(data_.begin(), data_.end(), default_value_);
}

void Costmap2D::resetWindow(const CellWindow& window, std::uint8_t value)
{
  const CellWindow w = window.clipped(size_x_, size_y_);
  for (int iy = w.min_y; iy < w.max_y; ++iy)
  {
    std::uint8_t* row = data_.data() + index(w.min_x, iy);
    std::fill(row, row + w.width(), value);
  }
}

bool Costmap2D::copyWindowFrom(const Costmap2D& source, const CellWindow& window)
{
  if (source.size_x_ != size_x_ || source.size_y_ != size_y_)
  {
    return false;
  }
  const CellWindow w = window.clipped(size_x_, size_y_);
  for (int iy = w.min_y; iy < w.max_y; ++iy)
  {
    const std::size_t i = index(w.min_x, iy);
    std::copy(source.data_.begin() + static_cast<std::ptrdiff_t>(i),
              source.data_.begin() + static_cast<std::ptrdiff_t>(i + static_cast<std::size_t>(w.width())),
              data_.begin() + static_cast<std::ptrdiff_t>(i));
  }
  return true;
}

bool Costmap2D::sameGeometry(const Costmap2D& other) const
{
  return size_x_ == other.size_x_ && size_y_ == other.size_y_ && std::abs(resolution_ - other.resolution_) < 1e-9 &&
         std::abs(origin_x_ - other.origin_x_) < 1e-9 && std::abs(origin_y_ - other.origin_y_) < 1e-9;
}

bool Costmap2D::worldToMap(double wx, double wy, int& ix, int& iy) const
{
  if (!std::isfinite(wx) || !std::isfinite(wy))
  {
    return false;
  }
  const double fx = std::floor((wx - origin_x_) / resolution_);
  const double fy = std::floor((wy - origin_y_) / resolution_);
  if (fx < 0.0 || fy < 0.0 || fx >= size_x_ || fy >= size_y_)
  {
    return false;
  }
  ix = static_cast<int>(fx);
  iy = static_cast<int>(fy);
  return true;
}

void Costmap2D::worldToMapNoBounds(double wx, double wy, int& ix, int& iy) const
{
  // clamp to the int range first so that far-away (or infinite) points stay defined
  constexpr double kLimit = 1e9;
  const double fx = std::floor((wx - origin_x_) / resolution_);
  const double fy = std::floor((wy - origin_y_) / resolution_);
  ix = static_cast<int>(std::isnan(fx) ? 0.0 : std::max(-kLimit, std::min(kLimit, fx)));
  iy = static_cast<int>(std::isnan(fy) ? 0.0 : std::max(-kLimit, std::min(kLimit, fy)));
}

void Costmap2D::worldToMapEnforceBounds(double wx, double wy, int& ix, int& iy) const
{
  worldToMapNoBounds(wx, wy, ix, iy);
  ix = std::max(0, std::min(ix, size_x_ - 1));
  iy = std::max(0, std::min(iy, size_y_ - 1));
}

void Costmap2D::mapToWorld(int ix, int iy, double& wx, double& wy) const
{
  wx = origin_x_ + (ix + 0.5) * resolution_;
  wy = origin_y_ + (iy + 0.5) * resolution_;
}

CellWindow Costmap2D::boundsToWindow(const Bounds& bounds) const
{
  if (bounds.empty() || std::isnan(bounds.min_x) || std::isnan(bounds.min_y) || std::isnan(bounds.max_x) ||
      std::isnan(bounds.max_y))
  {
    return CellWindow{};
  }
  auto to_cell = [](double v, bool upper) {
    constexpr double kLimit = 1e9;
    const double c = upper ? std::ceil(v - kEdgeTolerance) : std::floor(v + kEdgeTolerance);
    return static_cast<int>(std::max(-kLimit, std::min(kLimit, c)));
  };
  CellWindow w;
  w.min_x = to_cell((bounds.min_x - origin_x_) / resolution_, false);
  w.min_y = to_cell((bounds.min_y - origin_y_) / resolution_, false);
  w.max_x = to_cell((bounds.max_x - origin_x_) / resolution_, true);
  w.max_y = to_cell((bounds.max_y - origin_y_) / resolution_, true);
  // a degenerate box (a single point on a cell edge) still touches one cell
  if (w.max_x <= w.min_x)
  {
    w.max_x = w.min_x + 1;
  }
  if (w.max_y <= w.min_y)
  {
    w.max_y = w.min_y + 1;
  }
  return w.clipped(size_x_, size_y_);
}

Bounds Costmap2D::windowToBounds(const CellWindow& window) const
{
  Bounds b;
  if (window.empty())
  {
    return b;
  }
  b.expand(origin_x_ + window.min_x * resolution_, origin_y_ + window.min_y * resolution_);
  b.expand(origin_x_ + window.max_x * resolution_, origin_y_ + window.max_y * resolution_);
  return b;
}

int Costmap2D::cellDistance(double world_distance) const
{
  if (!(world_distance > 0.0))
  {
    return 0;
  }
  return static_cast<int>(std::ceil(world_distance / resolution_ - kEdgeTolerance));
}

}  // namespace costmap
}  // namespace e2map
