#include "io/yaml_fields.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "io/fs.hpp"

namespace e2map
{
namespace io
{

Status loadYaml(const std::string& path, YAML::Node& node)
{
  if (!isFile(path))
    return Status::failure(ErrorCode::kNotFound, path + ": missing file");
  try
  {
    node = YAML::LoadFile(path);
  }
  catch (const YAML::Exception& e)
  {
    return Status::failure(ErrorCode::kInvalidInput, path + ": bad YAML (" + e.what() + ")");
  }
  if (!node.IsMap())
    return Status::failure(ErrorCode::kInvalidInput, path + ": bad YAML (expected a mapping at the top level)");
  return Status::success();
}

Status getOrigin(const YAML::Node& node, double origin[3], const std::string& path)
{
  const auto bad = [&path](const std::string& why) { return Status::failure(ErrorCode::kInvalidInput, path + why); };
  const YAML::Node o = node["origin"];
  if (!o)
    return bad(": missing key 'origin'");
  if (!o.IsSequence() || o.size() < 2 || o.size() > 3)
    return bad(": 'origin' must be [x, y, yaw]");
  try
  {
    origin[0] = o[0].as<double>();
    origin[1] = o[1].as<double>();
    origin[2] = o.size() > 2 ? o[2].as<double>() : 0.0;
  }
  catch (const YAML::Exception&)
  {
    return bad(": 'origin' must hold numbers");
  }
  if (!std::isfinite(origin[0]) || !std::isfinite(origin[1]) || !std::isfinite(origin[2]))
    return bad(": 'origin' must be finite");
  if (origin[2] != 0.0)
    return bad(": origin yaw " + std::to_string(origin[2]) + " is not supported (must be 0)");
  return Status::success();
}

std::string yamlDouble(double v)
{
  std::string s;
  for (int precision = 15; precision <= 17; ++precision)
  {
    std::ostringstream os;
    os.precision(precision);
    os << v;
    s = os.str();
    if (std::strtod(s.c_str(), nullptr) == v)
      break;
  }
  if (s.find_first_of(".eEn") == std::string::npos)
    s += ".0";
  return s;
}

std::string yamlString(const std::string& s)
{
  std::string out = "\"";
  for (char c : s)
  {
    if (c == '"' || c == '\\')
      out.push_back('\\');
    out.push_back(c);
  }
  return out + "\"";
}

}  // namespace io
}  // namespace e2map
