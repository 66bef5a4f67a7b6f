#pragma once
// Map I/O of E2Maps (Kim et al. 2024), one header per format:
//   io/image_io.hpp        map images (PGM, PNG, ...) through OpenCV
//   io/map_server_yaml.hpp map_server YAML + image maps
//   io/e2map_directory.hpp the E2Map directory format (doc/e2map_format.md), loadMap, saveMap
//   io/experience_journal.hpp the journal of a map's events; io/map_store.hpp a server's store
// Every function returns an e2map::Status (result.hpp) whose message names the file and the
// problem; on a failed load the output is left unchanged. Saves are atomic.

#include <e2map_core/io/e2map_directory.hpp>
#include <e2map_core/io/experience_journal.hpp>
#include <e2map_core/io/image_io.hpp>
#include <e2map_core/io/map_server_yaml.hpp>
#include <e2map_core/result.hpp>
