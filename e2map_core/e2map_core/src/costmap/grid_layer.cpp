#include "e2map_core/costmap/grid_layer.hpp"

#include <algorithm>

#include "e2map_core/costmap/layered_costmap.hpp"

namespace e2map
{
namespace costmap
{
void GridLayer::matchSize()
{
  if (layered_costmap_ == nullptr)
  {
    return;
  }
  const Costmap2D& master = layered_costmap_->costmap();
  grid_.resize(master.sizeX(), master.sizeY(), master.resolution(), master.originX(), master.originY());
}

bool combinationFromParameter(int value, CombinationMethod& method, std::string& error)
{
  switch (value)
  {
    case 0:
      method = CombinationMethod::kOverwrite;
      return true;
    case 1:
      method = CombinationMethod::kMaximum;
      return true;
    case 2:
      method = CombinationMethod::kAddition;
      return true;
    case 99:
      method = CombinationMethod::kNothing;
      return true;
    default:
      error = "combination_method must be 0 (overwrite), 1 (maximum), 2 (addition) or 99 (nothing), got " +
              std::to_string(value);
      return false;
  }
}

void GridLayer::onOriginChanged()
{
  if (layered_costmap_ == nullptr)
  {
    return;
  }
  const Costmap2D& master = layered_costmap_->costmap();
  grid_.updateOrigin(master.originX(), master.originY());
}

void GridLayer::combine(Costmap2D& master, const CellWindow& window, CombinationMethod method,
                        bool unknown_as_free) const
{
  if (!grid_.sameGeometry(master) || method == CombinationMethod::kNothing)
  {
    return;  // not matched yet (matchSize runs on the next resize), or nothing to write
  }
  const CellWindow w = master.clip(window);
  for (int iy = w.min_y; iy < w.max_y; ++iy)
  {
    const std::size_t base = master.index(w.min_x, iy);
    const std::uint8_t* src = grid_.data() + base;
    std::uint8_t* dst = master.data() + base;
    for (int k = 0; k < w.width(); ++k)
    {
      const std::uint8_t v = unknown_as_free && src[k] == kNoInformation ? kFreeSpace : src[k];
      switch (method)
      {
        case CombinationMethod::kTrueOverwrite:
          dst[k] = v;
          break;
        case CombinationMethod::kOverwrite:
          if (v != kNoInformation)
          {
            dst[k] = v;
          }
          break;
        case CombinationMethod::kMaximum:
          if (v != kNoInformation && (dst[k] == kNoInformation || dst[k] < v))
          {
            dst[k] = v;
          }
          break;
        case CombinationMethod::kAddition:
          if (v != kNoInformation)
          {
            const int sum = dst[k] == kNoInformation ? v : dst[k] + v;
            dst[k] = static_cast<std::uint8_t>(std::min(sum, static_cast<int>(kMaxNonObstacle)));
          }
          break;
        case CombinationMethod::kNothing:
          break;
      }
    }
  }
}

void GridLayer::touchCell(int ix, int iy, Bounds& bounds) const
{
  touchWindow(CellWindow{ix, iy, ix + 1, iy + 1}, bounds);
}

void GridLayer::touchWindow(const CellWindow& window, Bounds& bounds) const
{
  bounds.expand(grid_.windowToBounds(window));
}

}  // namespace costmap
}  // namespace e2map
