#include "e2map_planner/mppi/types.hpp"

namespace e2map
{
namespace mppi
{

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
