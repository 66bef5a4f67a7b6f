#pragma once
// A small reader for map_server map files (YAML + PGM/PNG image), ROS-free. Keys:
// image, resolution, origin [x, y, yaw], negate, occupied_thresh, free_thresh, mode
// (trinary (default), scale, raw). As map_server: p = (255 - pixel) / 255 (pixel / 255
// when negate), occupied if p > occupied_thresh (100), free if p < free_thresh (0),
// otherwise unknown (-1) in trinary mode, or 99 * (p - free) / (occupied - free) rounded
// in scale mode; raw copies the pixel value (255 and values > 100 become -1). Image row 0
// is the top of the map (largest y).

#include <cstdint>
#include <string>
#include <vector>

namespace e2map
{
namespace costmap
{
/// An occupancy grid in nav_msgs/OccupancyGrid conventions.
struct OccupancyData
{
  int width = 0;              ///< cells
  int height = 0;             ///< cells
  double resolution = 0.05;   ///< m / cell
  double origin_x = 0.0;      ///< m, lower-left corner of cell (0, 0)
  double origin_y = 0.0;      ///< m
  double origin_yaw = 0.0;    ///< rad (only 0 is supported by the costmap)
  std::vector<std::int8_t> data;  ///< row-major, 0..100 or -1
};

/// Read a map_server YAML file (the image path is relative to the YAML's folder unless
/// absolute). Returns false with a message and leaves `out` untouched on any problem
/// (missing file, bad key, unreadable image, thresholds outside [0, 1]).
bool loadMapServerFile(const std::string& yaml_path, OccupancyData& out, std::string& error);

}  // namespace costmap
}  // namespace e2map
