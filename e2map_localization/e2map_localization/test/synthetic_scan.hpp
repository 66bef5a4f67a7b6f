#pragma once
// Test helpers: a small non-symmetric room and laser scans ray-cast in it.

#include <cstdint>
#include <vector>

#include <e2map_core/grid_geometry.hpp>
#include <e2map_localization/monte_carlo_localizer.hpp>

namespace e2map::test
{

/// A 6 m x 4 m room (0.05 m cells) with walls and three obstacles placed so that no
/// rotation or mirror of the room maps it onto itself.
struct SyntheticRoom
{
  GridGeometry geometry;
  std::vector<int8_t> occupancy;
};

/// The room described above.
SyntheticRoom makeRoom();

/// A 360-beam scan (angle_min -pi) ray-cast from `pose` in `room`; beams that hit nothing
/// within range_max get +inf.
LaserScan2D castScan(const SyntheticRoom& room, const Pose2& pose, double range_max = 8.0, int beams = 360);

}  // namespace e2map::test
