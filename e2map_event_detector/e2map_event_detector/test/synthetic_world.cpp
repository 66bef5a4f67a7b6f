#include "synthetic_world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace e2map::test
{
namespace
{
constexpr double kRes = 0.05;

/// Ray (o, unit d) to segment: distance or +inf.
double hit(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const Segment& s)
{
  const Eigen::Vector2d e = s.b - s.a;
  const double den = d.x() * e.y() - d.y() * e.x();
  if (std::abs(den) < 1e-12)
    return std::numeric_limits<double>::infinity();
  const Eigen::Vector2d w = s.a - o;
  const double t = (w.x() * e.y() - w.y() * e.x()) / den;
  const double u = (w.x() * d.y() - w.y() * d.x()) / den;
  return (t > 0.0 && u >= 0.0 && u <= 1.0) ? t : std::numeric_limits<double>::infinity();
}

double hit(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const Circle& c)
{
  const Eigen::Vector2d m = o - c.centre;
  const double b = m.dot(d);
  const double disc = b * b - (m.squaredNorm() - c.radius * c.radius);
  if (disc < 0.0)
    return std::numeric_limits<double>::infinity();
  const double t = -b - std::sqrt(disc);
  return t > 0.0 ? t : std::numeric_limits<double>::infinity();
}
}  // namespace

SyntheticWorld::SyntheticWorld(double width, double height)
  : geometry_(kRes, 0.0, 0.0, static_cast<int>(std::lround(width / kRes)), static_cast<int>(std::lround(height / kRes)))
  , occupancy_(geometry_.size(), 0)
  , labels_(geometry_.size(), 0)
{
  const Eigen::Vector2d p00(0.025, 0.025), p10(width - 0.025, 0.025), p11(width - 0.025, height - 0.025),
      p01(0.025, height - 0.025);
  addMapped(Segment{p00, p10});
  addMapped(Segment{p10, p11});
  addMapped(Segment{p11, p01});
  addMapped(Segment{p01, p00});
}

void SyntheticWorld::draw(const Segment& s, uint16_t label, bool occupy)
{
  const double len = (s.b - s.a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(len / (0.25 * kRes))));
  for (int k = 0; k <= steps; ++k)
  {
    const Eigen::Vector2d p = s.a + (s.b - s.a) * (static_cast<double>(k) / steps);
    int ix = 0, iy = 0;
    if (!geometry_.worldToCell(p.x(), p.y(), ix, iy))
      continue;
    if (occupy)
      occupancy_[geometry_.index(ix, iy)] = 100;
    if (label)
      labels_[geometry_.index(ix, iy)] = label;
  }
}

void SyntheticWorld::addMapped(const Segment& s)
{
  mapped_.segments.push_back(s);
  draw(s, 0, true);
}

void SyntheticWorld::addMapped(const Circle& c)
{
  mapped_.circles.push_back(c);
  for (int iy = 0; iy < geometry_.height(); ++iy)
    for (int ix = 0; ix < geometry_.width(); ++ix)
    {
      double x = 0, y = 0;
      geometry_.cellToWorld(ix, iy, x, y);
      if ((Eigen::Vector2d(x, y) - c.centre).norm() <= c.radius + 0.5 * kRes)
        occupancy_[geometry_.index(ix, iy)] = 100;
    }
}

void SyntheticWorld::markDoor(const Segment& s)
{
  draw(s, 1, false);
}

ScanObservation SyntheticWorld::scan(double stamp, const PlanarPose& robot, const Shapes& extra) const
{
  ScanObservation s;
  s.stamp = stamp;
  s.robot_pose = robot;
  s.angle_min = -M_PI;
  s.angle_increment = 2.0 * M_PI / 360.0;
  s.range_min = 0.1;
  s.range_max = 8.0;
  const Eigen::Vector2d o(robot.x, robot.y);
  s.ranges.resize(360);
  for (int i = 0; i < 360; ++i)
  {
    const double a = robot.yaw + s.angle_min + i * s.angle_increment;
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    double best = std::numeric_limits<double>::infinity();
    for (const Shapes* shapes : {&mapped_, &extra})
    {
      for (const auto& seg : shapes->segments)
        best = std::min(best, hit(o, d, seg));
      for (const auto& c : shapes->circles)
        best = std::min(best, hit(o, d, c));
    }
    s.ranges[i] = best > s.range_max ? std::numeric_limits<float>::infinity() : static_cast<float>(best);
  }
  return s;
}

}  // namespace e2map::test
