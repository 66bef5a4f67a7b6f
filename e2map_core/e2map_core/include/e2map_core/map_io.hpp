#pragma once
// Loading and saving E2Maps (Kim et al. 2024): the directory format of
// e2map_core/doc/e2map_format.md, and plain map_server YAML+PGM maps as a starting map.
// Every function returns a result with a message naming the file and the problem; on a
// failed load the output map is left unchanged. Saves are atomic (tmp + fsync + rename,
// header last).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <e2map_core/e2map.hpp>
#include <e2map_core/grid_geometry.hpp>

namespace e2map
{

/// Success flag plus a message (the reason on failure).
struct IoResult
{
  bool ok = false;
  std::string message;
  static IoResult success(const std::string& msg = "") { return IoResult{true, msg}; }
  static IoResult failure(const std::string& msg) { return IoResult{false, msg}; }
};

/// A binary (P5) or ASCII (P2) PGM image, 8-bit, rows top to bottom as in the file.
struct PgmImage
{
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;  ///< row-major, first row = top of the image
};

/// Reads a P5/P2 PGM with maxval <= 255 (comments allowed).
IoResult readPgm(const std::string& path, PgmImage& image);
/// Writes a P5 PGM atomically (tmp + fsync + rename).
IoResult writePgm(const std::string& path, const PgmImage& image);

/// map_server YAML fields (map_server semantics).
struct MapServerInfo
{
  std::string image;            ///< image path as written in the YAML
  std::string image_path;       ///< resolved absolute/relative-to-YAML path
  double resolution = 0.0;      ///< [m/cell]
  double origin[3] = {0, 0, 0}; ///< x [m], y [m], yaw [rad]
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  std::string mode = "trinary"; ///< "trinary", "scale" or "raw"
};

/// An occupancy grid read from a map_server YAML+PGM (map order: row 0 = bottom).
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

/// Decodes an image file into 8-bit grey pixels (first row = top); readPgm by default.
using MapImageReader = std::function<IoResult(const std::string& path, PgmImage& image)>;

/// Reads a map_server YAML and its image: p = (255 - v) / 255, or v / 255 with negate;
/// p > occupied_thresh -> occupied, p < free_thresh -> free, else unknown, the finer
/// values of modes "scale" and "raw" as `values` says. The image's first row is the top
/// of the map (max y); its path is relative to the YAML's folder unless absolute.
/// Rejects yaw != 0, non-positive or non-finite resolution, thresholds out of [0, 1] or
/// free_thresh > occupied_thresh, an unknown mode, a missing/damaged image.
IoResult loadMapServerYaml(const std::string& yaml_path, OccupancyMap& map,
                           MapServerValues values = MapServerValues::kTrinary,
                           const MapImageReader& read_image = readPgm);

/// Writes a map_server YAML (image = `<base>.pgm`) and PGM (0 occupied, 254 free, 205 unknown)
/// into `dir` atomically, PGM first.
IoResult saveMapServerYaml(const std::string& dir, const std::string& base, const GridGeometry& geometry,
                           const std::vector<int8_t>& occupancy);

/// Loads an E2Map from an E2Map directory (or its e2map.yaml), or from a plain map_server
/// YAML (no features, emotion initialised from the occupied cells with `plain_config`).
/// The emotion config of an E2Map directory comes from its header. Map unchanged on error.
IoResult loadMap(const std::string& path, const EmotionConfig& plain_config, E2Map& map);

/// Loads an E2Map directory only (path = directory or its e2map.yaml).
IoResult loadE2MapDirectory(const std::string& path, E2Map& map);

/// Saves an E2Map directory (created if missing). Every file goes to `<name>.tmp`, is
/// fsynced and renamed; e2map.yaml last. Stale features*.npy / labels.npy are removed
/// when the map has none.
IoResult saveMap(const E2Map& map, const std::string& dir);

/// Reads object labels for a map from a YAML with keys labels_image (a PGM of the map's
/// size, map_server row order: top row first; pixel k > 0 = label_names[k-1], 0 = none)
/// and label_names, as in the sample room's objects.yaml. Sets them on the map.
IoResult loadObjectLabels(const std::string& objects_yaml, E2Map& map);

/// True if `path` looks like an E2Map directory (or its e2map.yaml).
bool isE2MapPath(const std::string& path);

}  // namespace e2map
