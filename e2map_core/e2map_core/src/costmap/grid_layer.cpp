#include "e2map_core/costmap/grid_layer.hpp"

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

void GridLayer::combine(Costmap2D& master, const CellWindow& window, CombinationMethod method) const
{
  if (!grid_.sameGeometry(master))
  {
    return;  // not matched yet (matchSize runs on the next resize)
  }
  const CellWindow w = master.clip(window);
  for (int iy = w.min_y; iy < w.max_y; ++iy)
  {
    const std::size_t base = master.index(w.min_x, iy);
    const std::uint8_t* src = grid_.data() + base;
    std::uint8_t* dst = master.data() + base;
    for (int k = 0; k < w.width(); ++k)
    {
      const std::uint8_t v = src[k];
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
