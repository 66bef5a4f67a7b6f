#pragma once
// map_server maps: a YAML (image, resolution, origin, negate, thresholds, mode) and its
// image (PGM, PNG, ... read by e2map_core/io/image_io.hpp), as the starting map of an
// E2Map and as the occupancy part of an E2Map directory.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <e2map_core/e2map.hpp>  // kFreeCell, kOccupiedCell, kUnknownCell
#include <e2map_core/grid_geometry.hpp>
#include <e2map_core/io/image_io.hpp>
#include <e2map_core/result.hpp>

namespace e2map
{

/// map_server YAML fields (map_server semantics).
struct MapServerInfo
{
  std::string image;             ///< image path as written in the YAML
  std::string image_path;        ///< resolved absolute/relative-to-YAML path
  double resolution = 0.0;       ///< [m/cell]
  double origin[3] = {0, 0, 0};  ///< x [m], y [m], yaw [rad]
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  std::string mode = "trinary";  ///< "trinary", "scale" or "raw"
};

/// An occupancy grid read from a map_server YAML + image (map order: row 0 = bottom).
struct OccupancyMap
{
  GridGeometry geometry;
  std::vector<int8_t> occupancy;  ///< 0..100 or -1 (see MapServerValues), row-major map order
  MapServerInfo info;
};

/// How loadMapServerYaml turns pixels into cell values.
enum class MapServerValues
{
  /// E2Map occupancy, kFreeCell / kOccupiedCell / kUnknownCell only: mode "scale" is read
  /// with the trinary thresholds, mode "raw" takes v <= 100 as the occupancy value
  /// (>= 50 occupied, else free) and v > 100 as unknown.
  kTrinary,
  /// map_server's own nav_msgs/OccupancyGrid values: "trinary" 0 / 100 / -1; "scale" as
  /// trinary but a cell between the thresholds gets round(99 * (p - free_thresh) /
  /// (occupied_thresh - free_thresh)); "raw" copies v (v > 100 -> -1).
  kOccupancyGrid
};

/// Decodes an image file into 8-bit grey pixels (first row = top). The library's one
/// reader is readMapImage; tests may pass another.
using MapImageReader = std::function<Status(const std::string& path, MapImage& image)>;

/// Reads a map_server YAML and its image: p = (255 - v) / 255, or v / 255 with negate;
/// p > occupied_thresh -> occupied, p < free_thresh -> free, else unknown, the finer
/// values of modes "scale" and "raw" as `values` says (v = the grey value of readMapImage:
/// colour averaged, alpha dropped). The image's first row is the top of the map (max y);
/// its path is relative to the YAML's folder unless absolute. Rejects yaw != 0,
/// non-positive or non-finite resolution, thresholds out of [0, 1] or free_thresh >
/// occupied_thresh, an unknown mode, a missing/damaged image. `map` unchanged on error.
Status loadMapServerYaml(const std::string& yaml_path, OccupancyMap& map,
                         MapServerValues values = MapServerValues::kTrinary,
                         const MapImageReader& read_image = readMapImage);

/// The map_server image of an occupancy grid: first row = top of the map, 0 occupied,
/// 254 free, 205 unknown.
MapImage occupancyImage(const GridGeometry& geometry, const std::vector<int8_t>& occupancy);

/// The map_server YAML text for `image` (trinary, negate 0, thresholds 0.65 / 0.196).
std::string mapServerYamlText(const std::string& image, const GridGeometry& geometry);

/// Writes a map_server YAML (image = `<base>.pgm`) and its PGM into `dir` atomically, PGM first.
Status saveMapServerYaml(const std::string& dir, const std::string& base, const GridGeometry& geometry,
                         const std::vector<int8_t>& occupancy);

}  // namespace e2map
