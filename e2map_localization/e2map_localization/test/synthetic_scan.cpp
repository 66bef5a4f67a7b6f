#include "synthetic_scan.hpp"

#include <cmath>
#include <limits>

#include <e2map_core/e2map.hpp>

namespace e2map::test
{

SyntheticRoom makeRoom()
{
  SyntheticRoom room;
  room.geometry = GridGeometry(0.05, 0.0, 0.0, 120, 80);
  room.occupancy.assign(room.geometry.size(), kFreeCell);
  const auto fill = [&room](double x0, double y0, double x1, double y1) {
    for (int iy = 0; iy < room.geometry.height(); ++iy)
      for (int ix = 0; ix < room.geometry.width(); ++ix)
      {
        double wx = 0.0, wy = 0.0;
        room.geometry.cellToWorld(ix, iy, wx, wy);
        if (wx >= x0 && wx <= x1 && wy >= y0 && wy <= y1)
          room.occupancy[room.geometry.index(ix, iy)] = kOccupiedCell;
      }
  };
  fill(0.0, 0.0, 6.0, 0.1);  // outer walls
  fill(0.0, 3.9, 6.0, 4.0);
  fill(0.0, 0.0, 0.1, 4.0);
  fill(5.9, 0.0, 6.0, 4.0);
  fill(1.0, 0.8, 1.6, 1.4);  // a box
  fill(4.0, 2.5, 4.1, 4.0);  // a wall stub from the top
  fill(4.6, 0.1, 5.0, 0.6);  // a small box on the bottom wall
  fill(2.2, 2.8, 2.5, 3.0);  // a small box near the top
  return room;
}

LaserScan2D castScan(const SyntheticRoom& room, const Pose2& pose, double range_max, int beams)
{
  LaserScan2D scan;
  scan.angle_min = -M_PI;
  scan.angle_increment = 2.0 * M_PI / beams;
  scan.range_min = 0.05;
  scan.range_max = range_max;
  scan.ranges.resize(static_cast<std::size_t>(beams));
  const double step = 0.005;
  for (int i = 0; i < beams; ++i)
  {
    const double a = pose.yaw + scan.angle_min + i * scan.angle_increment;
    float range = std::numeric_limits<float>::infinity();
    for (double r = 0.0; r < range_max; r += step)
    {
      int ix = 0, iy = 0;
      if (!room.geometry.worldToCell(pose.x + r * std::cos(a), pose.y + r * std::sin(a), ix, iy))
        break;
      if (room.occupancy[room.geometry.index(ix, iy)] >= 50)
      {
        range = static_cast<float>(r);
        break;
      }
    }
    scan.ranges[static_cast<std::size_t>(i)] = range;
  }
  return scan;
}

}  // namespace e2map::test
