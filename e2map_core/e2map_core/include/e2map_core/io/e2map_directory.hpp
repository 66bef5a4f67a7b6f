#pragma once
// E2Map directories (e2map_core/doc/e2map_format.md): loading, saving, and the entry point
// that also takes a plain map_server YAML as a starting map. Every function returns a
// Status whose message names the file and the problem; on a failed load the output map is
// left unchanged. Saves are atomic (unique temporary files, fsync, rename, header last).

#include <string>

#include <e2map_core/e2map.hpp>
#include <e2map_core/result.hpp>

namespace e2map
{

/// Loads an E2Map from an E2Map directory (or its e2map.yaml), or from a plain map_server
/// YAML (no features, emotion initialised from the occupied cells with `plain_config`).
/// The emotion config of an E2Map directory comes from its header. Map unchanged on error.
Status loadMap(const std::string& path, const EmotionConfig& plain_config, E2Map& map);

/// Loads an E2Map directory only (path = directory or its e2map.yaml).
Status loadE2MapDirectory(const std::string& path, E2Map& map);

/// Saves an E2Map directory (created if missing). Every file goes to a unique temporary
/// `<name>.tmp.XXXXXX`, is fsynced and renamed; e2map.yaml last. Stale features*.npy /
/// labels.npy are removed when the map has none.
Status saveMap(const E2Map& map, const std::string& dir);

/// Reads object labels for a map from a YAML with keys labels_image (an image of the map's
/// size, map_server row order: top row first; grey value k > 0 = label_names[k-1], 0 =
/// none) and label_names, as in the sample room's objects.yaml. Sets them on the map.
Status loadObjectLabels(const std::string& objects_yaml, E2Map& map);

/// True if `path` looks like an E2Map directory (or its e2map.yaml).
bool isE2MapPath(const std::string& path);

}  // namespace e2map
