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
  const bool good_resolution = std::isfinite(resolution) && resolution > 0.0;
  const bool good_origin = std::isfinite(origin_x) && std::isfinite(origin_y);
  geometry_ =
      GridGeometry(good_resolution ? resolution : geometry_.resolution(), good_origin ? origin_x : geometry_.originX(),
                   good_origin ? origin_y : geometry_.originY(), std::max(size_x, 0), std::max(size_y, 0));
  data_.assign(geometry_.size(), default_value_);
}

void Costmap2D::resetMap()
{
  std::fill(data_.begin(), data_.end(), default_value_);
}

void Costmap2D::updateOrigin(double new_origin_x, double new_origin_y)
{
  if (!std::isfinite(new_origin_x) || !std::isfinite(new_origin_y) || data_.empty())
  {
    return;
  }
  // truncated toward zero as costmap_2d, but a whole number of cells off by rounding noise
  // (0.1 / 0.05 = 1.9999999) counts as that number, so that layers following the master's
  // origin land exactly on it
  auto cells = [this](double d) {
    const double c = d / resolution();
    return static_cast<int>(std::abs(c - std::round(c)) < 1e-6 ? std::round(c) : c);
  };
  const int dx = cells(new_origin_x - originX());
  const int dy = cells(new_origin_y - originY());
  if (dx == 0 && dy == 0)
  {
    return;
  }
  const int sx = sizeX();
  const int sy = sizeY();
  std::vector<std::uint8_t> moved(data_.size(), default_value_);
  for (int iy = std::max(0, -dy); iy < std::min(sy, sy - dy); ++iy)
  {
    for (int ix = std::max(0, -dx); ix < std::min(sx, sx - dx); ++ix)
    {
      moved[index(ix, iy)] = data_[index(ix + dx, iy + dy)];
    }
  }
  data_.swap(moved);
  geometry_ = GridGeometry(resolution(), originX() + dx * resolution(), originY() + dy * resolution(), sx, sy);
}

void Costmap2D::resetWindow(const CellWindow& window, std::uint8_t value)
{
  const CellWindow w = clip(window);
  for (int iy = w.min_y; iy < w.max_y; ++iy)
  {
    std::uint8_t* row = data_.data() + index(w.min_x, iy);
    std::fill(row, row + w.width(), value);
  }
}

bool Costmap2D::copyWindowFrom(const Costmap2D& source, const CellWindow& window)
{
  if (source.sizeX() != sizeX() || source.sizeY() != sizeY())
  {
    return false;
  }
  const CellWindow w = clip(window);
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
  return sizeX() == other.sizeX() && sizeY() == other.sizeY() && std::abs(resolution() - other.resolution()) < 1e-9 &&
         std::abs(originX() - other.originX()) < 1e-9 && std::abs(originY() - other.originY()) < 1e-9;
}

std::uint8_t Costmap2D::costAt(double wx, double wy, std::uint8_t outside) const
{
  int ix = 0, iy = 0;
  return worldToMap(wx, wy, ix, iy) ? cost(ix, iy) : outside;
}

void Costmap2D::worldToMapNoBounds(double wx, double wy, int& ix, int& iy) const
{
  // clamp to the int range first so that far-away (or infinite) points stay defined
  constexpr double kLimit = 1e9;
  const double fx = std::floor((wx - originX()) / resolution());
  const double fy = std::floor((wy - originY()) / resolution());
  ix = static_cast<int>(std::isnan(fx) ? 0.0 : std::max(-kLimit, std::min(kLimit, fx)));
  iy = static_cast<int>(std::isnan(fy) ? 0.0 : std::max(-kLimit, std::min(kLimit, fy)));
}

void Costmap2D::worldToMapEnforceBounds(double wx, double wy, int& ix, int& iy) const
{
  worldToMapNoBounds(wx, wy, ix, iy);
  ix = std::max(0, std::min(ix, sizeX() - 1));
  iy = std::max(0, std::min(iy, sizeY() - 1));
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
  w.min_x = to_cell((bounds.min_x - originX()) / resolution(), false);
  w.min_y = to_cell((bounds.min_y - originY()) / resolution(), false);
  w.max_x = to_cell((bounds.max_x - originX()) / resolution(), true);
  w.max_y = to_cell((bounds.max_y - originY()) / resolution(), true);
  // a degenerate box (a single point on a cell edge) still touches one cell
  if (w.max_x <= w.min_x)
  {
    w.max_x = w.min_x + 1;
  }
  if (w.max_y <= w.min_y)
  {
    w.max_y = w.min_y + 1;
  }
  return clip(w);
}

Bounds Costmap2D::windowToBounds(const CellWindow& window) const
{
  Bounds b;
  if (window.empty())
  {
    return b;
  }
  b.expand(originX() + window.min_x * resolution(), originY() + window.min_y * resolution());
  b.expand(originX() + window.max_x * resolution(), originY() + window.max_y * resolution());
  return b;
}

int Costmap2D::cellDistance(double world_distance) const
{
  if (!(world_distance > 0.0))
  {
    return 0;
  }
  return static_cast<int>(std::ceil(world_distance / resolution() - kEdgeTolerance));
}

}  // namespace costmap
}  // namespace e2map
