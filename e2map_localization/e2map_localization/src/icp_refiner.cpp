#include <e2map_localization/icp_refiner.hpp>

#include <algorithm>
#include <cmath>

#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPosePDF.h>
#include <mrpt/slam/CICP.h>

namespace e2map
{

IcpRefiner::IcpRefiner(const LocalizerParams& params) : params_(params)
{
}

IcpRefiner::~IcpRefiner() = default;

void IcpRefiner::setMap(const GridGeometry& geometry, const std::vector<int8_t>& occupancy)
{
  auto points = std::make_shared<mrpt::maps::CSimplePointsMap>();
  const double res = geometry.resolution();
  for (int iy = 0; iy < geometry.height(); ++iy)
    for (int ix = 0; ix < geometry.width(); ++ix)
    {
      const std::size_t i = geometry.index(ix, iy);
      if (i < occupancy.size() && occupancy[i] >= 50)
        points->insertPoint(static_cast<float>(geometry.originX() + (ix + 0.5) * res),
                            static_cast<float>(geometry.originY() + (iy + 0.5) * res), 0.0f);
    }
  map_points_ = std::move(points);
}

IcpOutcome IcpRefiner::refine(const Pose2& guess, const LaserScan2D& scan) const
{
  IcpOutcome out;
  out.pose = guess;
  if (!map_points_ || map_points_->size() == 0)
  {
    out.reason = "no occupied cell in the map";
    return out;
  }
  // The scan's end points in the base frame.
  mrpt::maps::CSimplePointsMap local;
  const double limit = std::min(scan.range_max, params_.laser_max_range);
  const double c = std::cos(scan.sensor_pose.yaw), s = std::sin(scan.sensor_pose.yaw);
  for (std::size_t i = 0; i < scan.ranges.size(); ++i)
  {
    const double r = scan.ranges[i];
    if (!std::isfinite(r) || r < scan.range_min || r >= limit || r <= 0.0)
      continue;
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    const double sx = r * std::cos(a), sy = r * std::sin(a);
    local.insertPoint(static_cast<float>(scan.sensor_pose.x + c * sx - s * sy),
                      static_cast<float>(scan.sensor_pose.y + s * sx + c * sy), 0.0f);
  }
  if (local.size() < 10)
  {
    out.reason = "fewer than 10 usable beams";
    return out;
  }
  mrpt::slam::CICP icp;
  icp.options.maxIterations = static_cast<unsigned>(params_.icp_max_iterations);
  icp.options.thresholdDist = params_.icp_threshold_dist;
  icp.options.smallestThresholdDist = params_.icp_smallest_threshold_dist;
  icp.options.corresponding_points_decimation = 1;
  icp.options.skip_cov_calculation = true;
  mrpt::slam::CICP::TReturnInfo info;
  const auto pdf = icp.Align(map_points_.get(), &local, mrpt::poses::CPose2D(guess.x, guess.y, guess.yaw), info);
  const mrpt::poses::CPose2D mean = pdf->getMeanVal();
  out.goodness = info.goodness;
  out.iterations = info.nIterations;
  const Pose2 refined{mean.x(), mean.y(), mean.phi()};
  const Pose2 correction = relativePose(guess, refined);
  if (info.nIterations >= icp.options.maxIterations)
    out.reason = "did not converge in icp_max_iterations";
  else if (info.goodness < params_.icp_min_goodness)
    out.reason = "goodness " + std::to_string(info.goodness) + " below icp_min_goodness";
  else if (std::hypot(correction.x, correction.y) > params_.icp_max_correction_xy ||
           std::abs(correction.yaw) > params_.icp_max_correction_yaw)
    out.reason = "correction beyond icp_max_correction_xy / icp_max_correction_yaw";
  else
  {
    out.accepted = true;
    out.pose = refined;
  }
  return out;
}

}  // namespace e2map
