#include "e2map_core/costmap/footprint.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace e2map
{
namespace costmap
{
std::vector<FootprintPoint> makeCircleFootprint(double radius, int segments)
{
  std::vector<FootprintPoint> points;
  segments = std::max(segments, 3);
  // corners placed on the circle itself; the inscribed radius of the polygon is then
  // radius * cos(pi / segments), so the corners are pushed out to keep it at `radius`
  const double corner = radius / std::cos(M_PI / segments);
  for (int i = 0; i < segments; ++i)
  {
    const double a = 2.0 * M_PI * i / segments + M_PI / segments;
    points.push_back(FootprintPoint{corner * std::cos(a), corner * std::sin(a)});
  }
  return points;
}

double inscribedRadius(const std::vector<FootprintPoint>& footprint)
{
  if (footprint.size() < 3)
  {
    return 0.0;
  }
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < footprint.size(); ++i)
  {
    const FootprintPoint& a = footprint[i];
    const FootprintPoint& b = footprint[(i + 1) % footprint.size()];
    const double dx = b.x - a.x;
    const double dy = b.y - a.y;
    const double len2 = dx * dx + dy * dy;
    double t = len2 > 0.0 ? -(a.x * dx + a.y * dy) / len2 : 0.0;
    t = std::max(0.0, std::min(1.0, t));
    best = std::min(best, std::hypot(a.x + t * dx, a.y + t * dy));
  }
  return best;
}

double circumscribedRadius(const std::vector<FootprintPoint>& footprint)
{
  double best = 0.0;
  for (const FootprintPoint& p : footprint)
  {
    best = std::max(best, std::hypot(p.x, p.y));
  }
  return best;
}

bool validateFootprint(const std::vector<FootprintPoint>& footprint, std::string& error)
{
  if (footprint.size() < 3)
  {
    error = "footprint needs at least 3 points, got " + std::to_string(footprint.size());
    return false;
  }
  for (const FootprintPoint& p : footprint)
  {
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
    {
      error = "footprint has a non-finite coordinate";
      return false;
    }
  }
  return true;
}

}  // namespace costmap
}  // namespace e2map
