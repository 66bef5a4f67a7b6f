#pragma once
// YAML helpers of the map I/O (private to e2map_core): reading a file's keys with messages
// naming the file and key, and writing numbers and strings that read back exactly.

#include <string>

#include <yaml-cpp/yaml.h>

#include <e2map_core/result.hpp>

namespace e2map
{
namespace io
{

/// Loads a YAML file whose top level is a mapping; the message names the file.
Status loadYaml(const std::string& path, YAML::Node& node);

/// Reads node[key] into `out`. An absent or null key keeps `out` and is an error only when
/// `required` ("<path>: missing key '<key>'"); a value of the wrong type is "bad value".
template <typename T>
Status getScalar(const YAML::Node& node, const std::string& key, T& out, const std::string& path, bool required)
{
  const YAML::Node v = node[key];
  if (!v || v.IsNull())
  {
    if (required)
      return Status::failure(ErrorCode::kInvalidInput, path + ": missing key '" + key + "'");
    return Status::success();
  }
  try
  {
    out = v.as<T>();
  }
  catch (const YAML::Exception&)
  {
    return Status::failure(ErrorCode::kInvalidInput, path + ": bad value for '" + key + "'");
  }
  return Status::success();
}

/// Reads the required key `origin` = [x, y] or [x, y, yaw] (finite numbers, yaw 0).
Status getOrigin(const YAML::Node& node, double origin[3], const std::string& path);

/// Shortest of 15..17 significant digits that reads back as exactly v (always with a '.'
/// or an exponent, so YAML reads it as a float).
std::string yamlDouble(double v);
/// A double-quoted YAML string.
std::string yamlString(const std::string& s);

}  // namespace io
}  // namespace e2map
