#pragma once
// Robot footprint helpers (ROS-free): a polygon in the robot frame (metres) and the
// inscribed / circumscribed radii the inflation layer and the planners use.

#include <string>
#include <vector>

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

/// Check a polygon: at least 3 finite points. Returns false with a message otherwise.
bool validateFootprint(const std::vector<FootprintPoint>& footprint, std::string& error);

}  // namespace costmap
}  // namespace e2map
