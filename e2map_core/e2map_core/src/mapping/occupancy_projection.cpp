// Projection of the OctoMap tree to the 2-D occupancy grid (height band) and its OpenCV
// morphological clean-up.
#include <e2map_core/e2map.hpp>
#include <e2map_core/mapping/map_builder.hpp>

#include <octomap/OcTree.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace e2map
{
namespace mapping
{
namespace
{

/// Marks the cells under each leaf in the band: 1 in `occupied` or 1 in `free_cells`.
void markLeaves(const octomap::OcTree& tree, const MapBuilderConfig& c, const GridGeometry& g, cv::Mat& occupied,
                cv::Mat& free_cells)
{
  const double res = g.resolution();
  const double eps = 1e-4 * res;
  const octomap::point3d lo(static_cast<float>(g.originX()), static_cast<float>(g.originY()),
                            static_cast<float>(c.band_min_z));
  const octomap::point3d hi(static_cast<float>(g.originX() + g.width() * res),
                            static_cast<float>(g.originY() + g.height() * res), static_cast<float>(c.band_max_z));
  for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it)
  {
    const double half = 0.5 * it.getSize(), x = it.getX(), y = it.getY(), z = it.getZ();
    const bool small = it.getSize() <= tree.getResolution() * 1.01;
    const bool in_band =
        small ? (z >= c.band_min_z && z <= c.band_max_z) : (z + half > c.band_min_z && z - half < c.band_max_z);
    if (!in_band)
      continue;
    const bool occ = tree.isNodeOccupied(*it);
    const int x0 = std::max(0, static_cast<int>(std::floor((x - half - g.originX()) / res + eps)));
    const int x1 = std::min(g.width() - 1, static_cast<int>(std::floor((x + half - g.originX()) / res - eps)));
    const int y0 = std::max(0, static_cast<int>(std::floor((y - half - g.originY()) / res + eps)));
    const int y1 = std::min(g.height() - 1, static_cast<int>(std::floor((y + half - g.originY()) / res - eps)));
    cv::Mat& target = occ ? occupied : free_cells;
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix)
        target.at<uint8_t>(iy, ix) = 1;
  }
}

void morphology(cv::Mat& mask, int op, int cells)
{
  if (cells <= 1)
    return;
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(cells, cells));
  cv::morphologyEx(mask, mask, op, kernel);
}

}  // namespace

std::vector<int8_t> MapBuilder::occupancy() const
{
  const int w = geometry_.width(), h = geometry_.height();
  cv::Mat occupied = cv::Mat::zeros(h, w, CV_8U);
  cv::Mat free_cells = cv::Mat::zeros(h, w, CV_8U);
  markLeaves(*tree_, config_, geometry_, occupied, free_cells);
  morphology(occupied, cv::MORPH_CLOSE, config_.close_cells);
  morphology(occupied, cv::MORPH_OPEN, config_.open_cells);
  std::vector<int8_t> grid(geometry_.size(), kUnknownCell);
  for (int iy = 0; iy < h; ++iy)
    for (int ix = 0; ix < w; ++ix)
    {
      int8_t& cell = grid[geometry_.index(ix, iy)];
      if (occupied.at<uint8_t>(iy, ix))
        cell = kOccupiedCell;
      else if (free_cells.at<uint8_t>(iy, ix))
        cell = kFreeCell;
    }
  return grid;
}

}  // namespace mapping
}  // namespace e2map
