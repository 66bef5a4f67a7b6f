#include "e2map_planner/mppi/types.hpp"

#include <cmath>

namespace e2map
{
namespace mppi
{

bool CostGrid::valid() const
{
  return width > 0 && height > 0 &&
         data.size() == static_cast<size_t>(width) * static_cast<size_t>(height) &&
         std::isfinite(resolution) && resolution > 0.0 && std::isfinite(origin_x) &&
         std::isfinite(origin_y);
}

uint8_t CostGrid::costAt(double x, double y, uint8_t outside) const
{
  const double fx = (x - origin_x) / resolution;
  const double fy = (y - origin_y) / resolution;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < width && fy < height))
  {
    return outside;
  }
  const int ix = static_cast<int>(fx);
  const int iy = static_cast<int>(fy);
  return data[static_cast<size_t>(iy) * static_cast<size_t>(width) + static_cast<size_t>(ix)];
}

void Trajectories::resize(int batch, int time)
{
  x.resize(batch, time);
  y.resize(batch, time);
  yaw.resize(batch, time);
}

void ControlArrays::resize(int batch, int time)
{
  vx.resize(batch, time);
  vy.resize(batch, time);
  wz.resize(batch, time);
}

void ControlSequence::reset(int time)
{
  vx = Eigen::ArrayXf::Zero(time);
  vy = Eigen::ArrayXf::Zero(time);
  wz = Eigen::ArrayXf::Zero(time);
}

}  // namespace mppi
}  // namespace e2map
