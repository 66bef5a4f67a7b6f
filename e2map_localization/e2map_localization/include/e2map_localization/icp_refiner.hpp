#pragma once
// Optional ICP refinement of the localizer's estimate (LocalizerParams::icp_refine): MRPT's
// mrpt::slam::CICP (classic point-to-point ICP with shrinking correspondence thresholds)
// aligns the scan's end points to the centres of the map's occupied cells, starting at the
// filter's mean. The refined pose is accepted only when ICP converged, matched at least
// icp_min_goodness of the scan points, and moved the guess by no more than
// icp_max_correction_xy / icp_max_correction_yaw; otherwise the caller keeps the mean.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <e2map_core/grid_geometry.hpp>
#include <e2map_localization/monte_carlo_localizer.hpp>

namespace mrpt::maps
{
class CSimplePointsMap;
}

namespace e2map
{

/// What one ICP refinement found.
struct IcpOutcome
{
  bool accepted = false;    ///< converged with good quality: `pose` is the refined pose
  Pose2 pose;               ///< the refined pose if accepted, else the guess
  double goodness = 0.0;    ///< fraction of scan points with a correspondence (0..1)
  unsigned iterations = 0;  ///< ICP iterations run
  std::string reason;       ///< why it was refused (empty when accepted)
};

/// ICP of laser scans against an occupancy grid's occupied cells.
class IcpRefiner
{
public:
  /// A refiner using the icp_* fields and laser_max_range of `params`.
  explicit IcpRefiner(const LocalizerParams& params);
  ~IcpRefiner();
  IcpRefiner(const IcpRefiner&) = delete;
  IcpRefiner& operator=(const IcpRefiner&) = delete;

  /// The reference points: the centres of the cells >= 50 (occupied), map order.
  void setMap(const GridGeometry& geometry, const std::vector<int8_t>& occupancy);
  /// Aligns `scan` (base frame, via its sensor_pose) to the map starting at `guess`.
  IcpOutcome refine(const Pose2& guess, const LaserScan2D& scan) const;

private:
  LocalizerParams params_;
  std::shared_ptr<mrpt::maps::CSimplePointsMap> map_points_;
};

}  // namespace e2map
