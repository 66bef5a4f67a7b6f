#pragma once
// Robot footprint helpers (ROS-free): a polygon in the robot frame (metres), costmap_2d's
// string form "[[x, y], ...]" and footprint_padding, the checks a footprint must pass, the
// inscribed / circumscribed radii the inflation layer and the planners use, and the cells a
// footprint covers at a pose (footprint clearing).

#include <string>
#include <utility>
#include <vector>

#include "e2map_core/costmap/costmap_2d.hpp"

namespace e2map
{
namespace costmap
{
/// A point of the footprint polygon in the robot frame (x forward, y left), metres.
struct FootprintPoint
{
  double x = 0.0;  ///< m
  double y = 0.0;  ///< m
};

/// A polygon approximating a circle of `radius` metres with `segments` corners
/// (16 by default), as costmap_2d does for robot_radius.
std::vector<FootprintPoint> makeCircleFootprint(double radius, int segments = 16);

/// Distance (m) from the robot origin to the nearest edge of the polygon (0 for fewer
/// than 3 points).
double inscribedRadius(const std::vector<FootprintPoint>& footprint);

/// Distance (m) from the robot origin to the farthest corner of the polygon (0 when empty).
double circumscribedRadius(const std::vector<FootprintPoint>& footprint);

/// Check a polygon: at least 3 finite points, a non-zero area and no two edges that cross or
/// touch (other than neighbours at their shared corner). Returns false with the reason otherwise.
bool validateFootprint(const std::vector<FootprintPoint>& footprint, std::string& error);

/// Parse costmap_2d's string form of a footprint, "[[x, y], [x, y], ...]" (whitespace free,
/// numbers in C locale). Returns false with the reason (and `footprint` untouched) when the
/// text is not a list of [x, y] pairs; the polygon itself is checked by validateFootprint.
bool parseFootprintString(const std::string& text, std::vector<FootprintPoint>& footprint, std::string& error);

/// costmap_2d's footprint_padding: every coordinate moved `padding` metres away from 0 along
/// its own axis (x += sign(x) * padding, y += sign(y) * padding; a 0 coordinate stays).
std::vector<FootprintPoint> padFootprint(const std::vector<FootprintPoint>& footprint, double padding);

/// The footprint placed at a robot pose (x, y in metres, yaw in radians): world points.
std::vector<FootprintPoint> transformFootprint(double x, double y, double yaw,
                                               const std::vector<FootprintPoint>& footprint);

/// The cells of `grid` a world polygon covers: the cells its outline passes through (Bresenham
/// between the corner cells) and every cell between the lowest and highest outline cell of each
/// column (exact for convex polygons, as costmap_2d's convexFillCells), clipped to the grid.
std::vector<std::pair<int, int>> polygonCells(const Costmap2D& grid, const std::vector<FootprintPoint>& polygon);

}  // namespace costmap
}  // namespace e2map
