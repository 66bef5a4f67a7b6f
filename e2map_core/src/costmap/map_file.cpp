#include "e2map_core/costmap/map_file.hpp"

#include <cmath>
#include <exception>
#include <utility>

#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

namespace e2map
{
namespace costmap
{
namespace
{
std::string folderOf(const std::string& path)
{
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}
}  // namespace

bool loadMapServerFile(const std::string& yaml_path, OccupancyData& out, std::string& error)
{
  YAML::Node doc;
  try
  {
    doc = YAML::LoadFile(yaml_path);
  }
  catch (const std::exception& e)
  {
    error = "cannot read map file '" + yaml_path + "': " + e.what();
    return false;
  }
  OccupancyData map;
  std::string image;
  std::string mode = "trinary";
  int negate = 0;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  try
  {
    if (!doc["image"] || !doc["resolution"] || !doc["origin"])
    {
      error = "map file '" + yaml_path + "' needs the keys image, resolution and origin";
      return false;
    }
    image = doc["image"].as<std::string>();
    map.resolution = doc["resolution"].as<double>();
    const YAML::Node origin = doc["origin"];
    if (!origin.IsSequence() || origin.size() != 3)
    {
      error = "map file '" + yaml_path + "': origin must be [x, y, yaw]";
      return false;
    }
    map.origin_x = origin[0].as<double>();
    map.origin_y = origin[1].as<double>();
    map.origin_yaw = origin[2].as<double>();
    if (doc["negate"])
    {
      negate = doc["negate"].as<int>();
    }
    if (doc["occupied_thresh"])
    {
      occupied_thresh = doc["occupied_thresh"].as<double>();
    }
    if (doc["free_thresh"])
    {
      free_thresh = doc["free_thresh"].as<double>();
    }
    if (doc["mode"])
    {
      mode = doc["mode"].as<std::string>();
    }
  }
  catch (const std::exception& e)
  {
    error = "map file '" + yaml_path + "' has a malformed key: " + e.what();
    return false;
  }
  if (!std::isfinite(map.resolution) || map.resolution <= 0.0 || !std::isfinite(map.origin_x) ||
      !std::isfinite(map.origin_y) || !std::isfinite(map.origin_yaw))
  {
    error = "map file '" + yaml_path + "': resolution must be > 0 and the origin finite";
    return false;
  }
  if (!(occupied_thresh >= 0.0 && occupied_thresh <= 1.0 && free_thresh >= 0.0 && free_thresh <= 1.0 &&
        free_thresh <= occupied_thresh))
  {
    error = "map file '" + yaml_path + "': thresholds must satisfy 0 <= free_thresh <= occupied_thresh <= 1";
    return false;
  }
  if (mode != "trinary" && mode != "scale" && mode != "raw")
  {
    error = "map file '" + yaml_path + "': unknown mode '" + mode + "' (trinary, scale or raw)";
    return false;
  }
  const std::string image_path = (!image.empty() && image[0] == '/') ? image : folderOf(yaml_path) + "/" + image;
  const cv::Mat img = cv::imread(image_path, cv::IMREAD_GRAYSCALE);
  if (img.empty())
  {
    error = "cannot read map image '" + image_path + "'";
    return false;
  }
  map.width = img.cols;
  map.height = img.rows;
  map.data.assign(static_cast<std::size_t>(map.width) * static_cast<std::size_t>(map.height), -1);
  for (int row = 0; row < img.rows; ++row)
  {
    const int iy = img.rows - 1 - row;
    for (int ix = 0; ix < img.cols; ++ix)
    {
      const int pixel = img.at<unsigned char>(row, ix);
      std::int8_t value = -1;
      if (mode == "raw")
      {
        value = pixel > 100 ? -1 : static_cast<std::int8_t>(pixel);
      }
      else
      {
        const double p = negate != 0 ? pixel / 255.0 : (255.0 - pixel) / 255.0;
        if (p > occupied_thresh)
        {
          value = 100;
        }
        else if (p < free_thresh)
        {
          value = 0;
        }
        else if (mode == "scale" && occupied_thresh - free_thresh > 1e-12)
        {
          value = static_cast<std::int8_t>(std::lround(99.0 * (p - free_thresh) / (occupied_thresh - free_thresh)));
        }
      }
      map.data[static_cast<std::size_t>(iy) * static_cast<std::size_t>(map.width) + static_cast<std::size_t>(ix)] =
          value;
    }
  }
  out = std::move(map);
  return true;
}

}  // namespace costmap
}  // namespace e2map
