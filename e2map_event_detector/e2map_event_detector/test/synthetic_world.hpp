#pragma once
// Synthetic scans for the event detector's tests: a room of segments and circles, the mapped
// ones rasterised into an occupancy grid, every shape (mapped or not) ray-cast by a 360-beam
// laser like the simulator's (1 deg, counter-clockwise from -pi, range 0.1-8 m).

#include <vector>

#include <Eigen/Core>

#include <e2map_core/grid_geometry.hpp>
#include <e2map_event_detector/detector_types.hpp>

namespace e2map::test
{

struct Segment
{
  Eigen::Vector2d a, b;
};
struct Circle
{
  Eigen::Vector2d centre;
  double radius;
};

/// Shapes in the map frame [m].
struct Shapes
{
  std::vector<Segment> segments;
  std::vector<Circle> circles;
};

/// A rectangular room [0, w] x [0, h] with mapped walls, an occupancy grid of the mapped
/// shapes (0.05 m cells) and any unmapped shapes added per scan.
class SyntheticWorld
{
public:
  SyntheticWorld(double width, double height);
  /// Adds a mapped shape (drawn into the grid).
  void addMapped(const Segment& s);
  void addMapped(const Circle& c);
  /// Grid geometry and occupancy (0 free, 100 occupied) of the mapped shapes.
  const GridGeometry& geometry() const { return geometry_; }
  const std::vector<int8_t>& occupancy() const { return occupancy_; }
  /// Label per cell (1 = "door" where markDoor() drew), for ObstacleMap labels.
  const std::vector<uint16_t>& labels() const { return labels_; }
  /// Marks the cells of a segment with label 1.
  void markDoor(const Segment& s);
  /// A scan at `stamp` from `robot` (laser at the robot origin) of the mapped shapes plus `extra`.
  ScanObservation scan(double stamp, const PlanarPose& robot, const Shapes& extra = {}) const;

private:
  void draw(const Segment& s, uint16_t label, bool occupy);
  GridGeometry geometry_;
  std::vector<int8_t> occupancy_;
  std::vector<uint16_t> labels_;
  Shapes mapped_;
};

}  // namespace e2map::test
