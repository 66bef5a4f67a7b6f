#include "e2map_core/costmap/footprint.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <locale>
#include <sstream>
#include <utility>

#include "e2map_core/costmap/raytrace.hpp"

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

namespace
{
double cross(const FootprintPoint& o, const FootprintPoint& a, const FootprintPoint& b)
{
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

bool onSegment(const FootprintPoint& p, const FootprintPoint& a, const FootprintPoint& b)
{
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

// True when segments ab and cd share a point.
bool segmentsMeet(const FootprintPoint& a, const FootprintPoint& b, const FootprintPoint& c, const FootprintPoint& d)
{
  const double d1 = cross(c, d, a);
  const double d2 = cross(c, d, b);
  const double d3 = cross(a, b, c);
  const double d4 = cross(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
  {
    return true;
  }
  return (d1 == 0 && onSegment(a, c, d)) || (d2 == 0 && onSegment(b, c, d)) || (d3 == 0 && onSegment(c, a, b)) ||
         (d4 == 0 && onSegment(d, a, b));
}

std::string pointText(const FootprintPoint& p)
{
  std::ostringstream s;
  s << "[" << p.x << ", " << p.y << "]";
  return s.str();
}

// One number at text[pos] (after blanks); advances pos. C locale, as YAML numbers.
bool readNumber(const std::string& text, std::size_t& pos, double& out)
{
  while (pos < text.size() && std::isspace(static_cast<unsigned char>(text[pos])))
  {
    ++pos;
  }
  std::size_t end = pos;
  while (end < text.size() && (std::isdigit(static_cast<unsigned char>(text[end])) || text[end] == '.' ||
                               text[end] == '-' || text[end] == '+' || text[end] == 'e' || text[end] == 'E'))
  {
    ++end;
  }
  if (end == pos)
  {
    return false;
  }
  std::istringstream s(text.substr(pos, end - pos));
  s.imbue(std::locale::classic());
  s >> out;
  if (!s || !s.eof())
  {
    return false;
  }
  pos = end;
  return true;
}

// The next non-blank character at text[pos] is `c`; advances past it.
bool expect(const std::string& text, std::size_t& pos, char c)
{
  while (pos < text.size() && std::isspace(static_cast<unsigned char>(text[pos])))
  {
    ++pos;
  }
  if (pos < text.size() && text[pos] == c)
  {
    ++pos;
    return true;
  }
  return false;
}
}  // namespace

bool validateFootprint(const std::vector<FootprintPoint>& footprint, std::string& error)
{
  const std::size_t n = footprint.size();
  if (n < 3)
  {
    error = "a footprint polygon needs at least 3 points, got " + std::to_string(n);
    return false;
  }
  for (const FootprintPoint& p : footprint)
  {
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
    {
      error = "point " + pointText(p) + " is not finite";
      return false;
    }
  }
  double area2 = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    area2 += cross(FootprintPoint{}, footprint[i], footprint[(i + 1) % n]);
  }
  if (std::abs(area2) < 1e-12)
  {
    error = "the polygon has no area (all points on one line)";
    return false;
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    for (std::size_t j = i + 1; j < n; ++j)
    {
      const bool neighbours = j == i + 1 || (i == 0 && j == n - 1);
      if (neighbours)
      {
        continue;
      }
      const FootprintPoint& a = footprint[i];
      const FootprintPoint& b = footprint[(i + 1) % n];
      const FootprintPoint& c = footprint[j];
      const FootprintPoint& d = footprint[(j + 1) % n];
      if (segmentsMeet(a, b, c, d))
      {
        error = "the polygon intersects itself (edge " + pointText(a) + "-" + pointText(b) + " meets edge " +
                pointText(c) + "-" + pointText(d) + ")";
        return false;
      }
    }
  }
  return true;
}

bool parseFootprintString(const std::string& text, std::vector<FootprintPoint>& footprint, std::string& error)
{
  std::vector<FootprintPoint> points;
  std::size_t pos = 0;
  if (!expect(text, pos, '['))
  {
    error = "expected '[' at the start of a list of [x, y] pairs";
    return false;
  }
  bool first = true;
  while (!expect(text, pos, ']'))
  {
    FootprintPoint p;
    if ((!first && !expect(text, pos, ',')) || !expect(text, pos, '[') || !readNumber(text, pos, p.x) ||
        !expect(text, pos, ',') || !readNumber(text, pos, p.y) || !expect(text, pos, ']'))
    {
      error = "expected a list of [x, y] pairs of numbers, failed at character " + std::to_string(pos);
      return false;
    }
    points.push_back(p);
    first = false;
  }
  while (pos < text.size() && std::isspace(static_cast<unsigned char>(text[pos])))
  {
    ++pos;
  }
  if (pos != text.size())
  {
    error = "unexpected text after the closing ']' at character " + std::to_string(pos);
    return false;
  }
  footprint = std::move(points);
  return true;
}

std::vector<FootprintPoint> padFootprint(const std::vector<FootprintPoint>& footprint, double padding)
{
  auto sign = [](double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); };
  std::vector<FootprintPoint> out = footprint;
  for (FootprintPoint& p : out)
  {
    p.x += sign(p.x) * padding;
    p.y += sign(p.y) * padding;
  }
  return out;
}

std::vector<FootprintPoint> transformFootprint(double x, double y, double yaw,
                                               const std::vector<FootprintPoint>& footprint)
{
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  std::vector<FootprintPoint> out;
  out.reserve(footprint.size());
  for (const FootprintPoint& p : footprint)
  {
    out.push_back(FootprintPoint{x + c * p.x - s * p.y, y + s * p.x + c * p.y});
  }
  return out;
}

std::vector<std::pair<int, int>> polygonCells(const Costmap2D& grid, const std::vector<FootprintPoint>& polygon)
{
  std::vector<std::pair<int, int>> cells;
  if (polygon.size() < 3 || grid.sizeX() == 0 || grid.sizeY() == 0)
  {
    return cells;
  }
  // outline: lowest and highest row per column (columns relative to the leftmost corner)
  std::vector<std::pair<int, int>> corners;
  for (const FootprintPoint& p : polygon)
  {
    int ix = 0;
    int iy = 0;
    grid.worldToMapNoBounds(p.x, p.y, ix, iy);
    corners.emplace_back(ix, iy);
  }
  int min_x = corners[0].first;
  int max_x = corners[0].first;
  for (const auto& c : corners)
  {
    min_x = std::min(min_x, c.first);
    max_x = std::max(max_x, c.first);
  }
  std::vector<int> low(static_cast<std::size_t>(max_x - min_x + 1), std::numeric_limits<int>::max());
  std::vector<int> high(low.size(), std::numeric_limits<int>::min());
  for (std::size_t i = 0; i < corners.size(); ++i)
  {
    const auto& a = corners[i];
    const auto& b = corners[(i + 1) % corners.size()];
    bresenhamLine(a.first, a.second, b.first, b.second, [&](int x, int y) {
      const auto k = static_cast<std::size_t>(x - min_x);
      low[k] = std::min(low[k], y);
      high[k] = std::max(high[k], y);
      return true;
    });
  }
  for (int x = std::max(min_x, 0); x <= std::min(max_x, grid.sizeX() - 1); ++x)
  {
    const auto k = static_cast<std::size_t>(x - min_x);
    for (int y = std::max(low[k], 0); y <= std::min(high[k], grid.sizeY() - 1); ++y)
    {
      cells.emplace_back(x, y);
    }
  }
  return cells;
}

}  // namespace costmap
}  // namespace e2map
