#include "e2map_core_ros/costmap/footprint_params.hpp"

#include <cmath>
#include <sstream>

namespace e2map
{
namespace costmap
{
namespace
{
bool toDouble(XmlRpc::XmlRpcValue& v, double& out)
{
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble)
  {
    out = static_cast<double>(v);
    return true;
  }
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt)
  {
    out = static_cast<int>(v);
    return true;
  }
  return false;
}

// The parameter's value as text for messages (a string in quotes, a list as YAML would show it).
std::string valueText(XmlRpc::XmlRpcValue& v)
{
  if (v.getType() == XmlRpc::XmlRpcValue::TypeString)
  {
    return "\"" + static_cast<std::string>(v) + "\"";
  }
  std::ostringstream s;
  v.write(s);
  return s.str();
}

// Look a parameter up from nh's namespace upwards (Costmap2DROS's searchParam); the full name or "".
std::string findParam(const ros::NodeHandle& nh, const std::string& key)
{
  std::string full;
  return nh.searchParam(key, full) ? full : std::string();
}
}  // namespace

bool footprintFromXmlRpc(XmlRpc::XmlRpcValue& value, std::vector<FootprintPoint>& out, std::string& error)
{
  std::vector<FootprintPoint> points;
  if (value.getType() == XmlRpc::XmlRpcValue::TypeString)
  {
    if (!parseFootprintString(static_cast<std::string>(value), points, error))
    {
      return false;
    }
  }
  else if (value.getType() == XmlRpc::XmlRpcValue::TypeArray)
  {
    for (int i = 0; i < value.size(); ++i)
    {
      FootprintPoint p;
      XmlRpc::XmlRpcValue& pair = value[i];
      if (pair.getType() != XmlRpc::XmlRpcValue::TypeArray || pair.size() != 2 || !toDouble(pair[0], p.x) ||
          !toDouble(pair[1], p.y))
      {
        error = "point " + std::to_string(i) + " is not a pair of numbers [x, y]";
        return false;
      }
      points.push_back(p);
    }
  }
  else
  {
    error = "expected a list of [x, y] pairs or its string form \"[[x, y], ...]\"";
    return false;
  }
  if (!validateFootprint(points, error))
  {
    return false;
  }
  out = points;
  return true;
}

bool footprintFromPolygon(const geometry_msgs::Polygon& polygon, std::vector<FootprintPoint>& out, std::string& error)
{
  std::vector<FootprintPoint> points;
  for (const auto& p : polygon.points)
  {
    points.push_back(FootprintPoint{p.x, p.y});
  }
  if (!validateFootprint(points, error))
  {
    return false;
  }
  out = points;
  return true;
}

bool loadFootprintParams(const ros::NodeHandle& nh, double default_radius, FootprintParams& out, std::string& error)
{
  FootprintParams result;
  const std::string padding_name = findParam(nh, "footprint_padding");
  if (!padding_name.empty())
  {
    XmlRpc::XmlRpcValue v;
    nh.getParam(padding_name, v);
    if (!toDouble(v, result.padding) || !std::isfinite(result.padding))
    {
      error = padding_name + " = " + valueText(v) + ": must be a finite number (m)";
      return false;
    }
  }
  const std::string footprint_name = findParam(nh, "footprint");
  const std::string radius_name = findParam(nh, "robot_radius");
  XmlRpc::XmlRpcValue fp;
  if (!footprint_name.empty() && nh.getParam(footprint_name, fp) &&
      !(fp.getType() == XmlRpc::XmlRpcValue::TypeArray && fp.size() == 0) &&
      !(fp.getType() == XmlRpc::XmlRpcValue::TypeString && static_cast<std::string>(fp).empty()))
  {
    std::string why;
    if (!footprintFromXmlRpc(fp, result.unpadded, why))
    {
      error = footprint_name + " = " + valueText(fp) + ": " + why;
      return false;
    }
  }
  else
  {
    double radius = default_radius;
    if (!radius_name.empty())
    {
      XmlRpc::XmlRpcValue v;
      nh.getParam(radius_name, v);
      if (!toDouble(v, radius) || !std::isfinite(radius) || radius <= 0.0)
      {
        error = radius_name + " = " + valueText(v) + ": must be a number > 0 (m)";
        return false;
      }
    }
    result.unpadded = makeCircleFootprint(radius);
  }
  result.padded = padFootprint(result.unpadded, result.padding);
  std::string why;
  if (!validateFootprint(result.padded, why))
  {
    error =
        padding_name + " = " + std::to_string(result.padding) + ": the padded footprint is not a polygon (" + why + ")";
    return false;
  }
  out = result;
  return true;
}

}  // namespace costmap
}  // namespace e2map
