#include "e2map_core/costmap/inflation.hpp"

#include <algorithm>
#include <cmath>

#include "e2map_core/costmap/cost_values.hpp"

namespace e2map
{
namespace costmap
{
namespace
{
constexpr double kDistanceTolerance = 1e-9;  // m, distances equal to a radius count as inside
}  // namespace

bool Inflator::configure(const InflationConfig& config, double resolution, std::string& error)
{
  if (!std::isfinite(resolution) || resolution <= 0.0)
  {
    error = "inflation: resolution must be positive and finite";
    return false;
  }
  if (!std::isfinite(config.inflation_radius) || config.inflation_radius < 0.0)
  {
    error = "inflation: inflation_radius must be finite and >= 0";
    return false;
  }
  if (!std::isfinite(config.cost_scaling_factor) || config.cost_scaling_factor < 0.0)
  {
    error = "inflation: cost_scaling_factor must be finite and >= 0";
    return false;
  }
  if (!std::isfinite(config.inscribed_radius) || config.inscribed_radius < 0.0)
  {
    error = "inflation: inscribed_radius must be finite and >= 0";
    return false;
  }
  config_ = config;
  resolution_ = resolution;
  // costmap_2d's reach: ceil(radius / resolution) cells, plain ceil (so 0.55 / 0.05, which is
  // 11.000000000000002 in double, reaches 12 cells there too); the inscribed cells always
  const int inflation_cells = static_cast<int>(std::ceil(config_.inflation_radius / resolution_));
  const int inscribed_cells = static_cast<int>(std::ceil(config_.inscribed_radius / resolution_ - 1e-6));
  cell_radius_ = std::max(inflation_cells, inscribed_cells);
  const int r = cell_radius_;
  const int side = 2 * r + 1;
  kernel_.assign(static_cast<std::size_t>(side) * static_cast<std::size_t>(side), kFreeSpace);
  for (int dy = -r; dy <= r; ++dy)
  {
    for (int dx = -r; dx <= r; ++dx)
    {
      // the cells within R cells (Euclidean, in cells) of the source, as costmap_2d's wavefront
      const double cells = std::hypot(static_cast<double>(dx), static_cast<double>(dy));
      const std::uint8_t cost = cells <= r ? costAtDistance(cells * resolution_) : kFreeSpace;
      kernel_[static_cast<std::size_t>((dy + r) * side + (dx + r))] = cost;
    }
  }
  return true;
}

std::uint8_t Inflator::costAtDistance(double distance) const
{
  if (!(distance >= 0.0))
  {
    return kFreeSpace;
  }
  if (distance == 0.0)
  {
    return kLethalObstacle;
  }
  if (distance <= config_.inscribed_radius + kDistanceTolerance)
  {
    return kInscribedInflatedObstacle;
  }
  if (distance > cell_radius_ * resolution_ + kDistanceTolerance)
  {
    return kFreeSpace;
  }
  const double factor = std::exp(-config_.cost_scaling_factor * (distance - config_.inscribed_radius));
  const double cost = std::floor((kInscribedInflatedObstacle - 1) * factor);
  return static_cast<std::uint8_t>(std::max(0.0, std::min(cost, static_cast<double>(kMaxNonObstacle))));
}

void Inflator::inflate(Costmap2D& master, const CellWindow& window)
{
  const CellWindow w = master.clip(window);
  if (w.empty() || kernel_.empty())
  {
    return;
  }
  const int r = cell_radius_;
  const int side = 2 * r + 1;
  const int ww = w.width();
  stamped_.assign(w.area(), kFreeSpace);
  // sources: boundary lethal cells within r of the window
  const CellWindow s = master.clip(w.grown(r));
  const int sx = master.sizeX();
  const int sy = master.sizeY();
  auto lethal = [&](int x, int y) { return master.cost(x, y) == kLethalObstacle; };
  for (int y = s.min_y; y < s.max_y; ++y)
  {
    for (int x = s.min_x; x < s.max_x; ++x)
    {
      if (!lethal(x, y))
      {
        continue;
      }
      const bool boundary = (x > 0 && !lethal(x - 1, y)) || (x + 1 < sx && !lethal(x + 1, y)) ||
                            (y > 0 && !lethal(x, y - 1)) || (y + 1 < sy && !lethal(x, y + 1));
      // an interior lethal cell only matters for itself (distance 0)
      const int reach = boundary ? r : 0;
      const int x0 = std::max(x - reach, w.min_x);
      const int x1 = std::min(x + reach + 1, w.max_x);
      const int y0 = std::max(y - reach, w.min_y);
      const int y1 = std::min(y + reach + 1, w.max_y);
      for (int cy = y0; cy < y1; ++cy)
      {
        const std::uint8_t* krow = kernel_.data() + static_cast<std::size_t>((cy - y + r) * side + (x0 - x + r));
        std::uint8_t* out = stamped_.data() + static_cast<std::size_t>((cy - w.min_y) * ww + (x0 - w.min_x));
        for (int k = 0; k < x1 - x0; ++k)
        {
          out[k] = std::max(out[k], krow[k]);
        }
      }
    }
  }
  // combine: maximum; an unknown master cell only gives way to inscribed / lethal (any cost
  // with inflate_unknown)
  const std::uint8_t unknown_floor = config_.inflate_unknown ? 1 : kInscribedInflatedObstacle;
  for (int y = w.min_y; y < w.max_y; ++y)
  {
    std::uint8_t* dst = master.data() + master.index(w.min_x, y);
    const std::uint8_t* src = stamped_.data() + static_cast<std::size_t>((y - w.min_y) * ww);
    for (int k = 0; k < ww; ++k)
    {
      const std::uint8_t v = src[k];
      if (dst[k] == kNoInformation)
      {
        if (v >= unknown_floor)
        {
          dst[k] = v;
        }
      }
      else if (v > dst[k])
      {
        dst[k] = v;
      }
    }
  }
}

}  // namespace costmap
}  // namespace e2map
