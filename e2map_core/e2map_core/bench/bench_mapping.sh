#!/usr/bin/env bash
# Benchmark of the RGB-D map builder (run by tools/bench.sh): writes one JSON object to $1.
#   mapping_fps                         160x120 depth+ids frames (384-d table) of a synthetic
#                                       room integrated per second, one core, Release
#   mapping_fps_320x240                 the same at 320x240
#   mapping_fps_octomap_discrete        160x120 with OctoMap's computeDiscreteUpdate key collection
#   mapping_fps_unfiltered              160x120 without VoxelGrid, one OctoMap ray per point
#   (frames per second of the benchmark thread's CPU time, so a shared machine counts one core)
#   mapping_points[_filtered]_per_frame valid points per frame, and after pass-through + VoxelGrid
# Environment: E2MAP_BENCH_MAPPING = path of the e2map_bench_mapping executable (found on the
# catkin workspace otherwise).
set -euo pipefail
out="${1:?usage: bench_mapping.sh <output.json>}"
here="$(cd "$(dirname "$0")" && pwd)"
exe="${E2MAP_BENCH_MAPPING:-}"
if [ -z "$exe" ]; then
  IFS=: read -r -a prefixes <<< "${CMAKE_PREFIX_PATH:-}"
  for p in "${prefixes[@]}" "$here/../../../.devel"; do
    if [ -x "$p/lib/e2map_core/e2map_bench_mapping" ]; then exe="$p/lib/e2map_core/e2map_bench_mapping"; break; fi
  done
fi
if [ -z "$exe" ] || [ ! -x "$exe" ]; then
  echo "bench_mapping: e2map_bench_mapping not found (build e2map_core first or set E2MAP_BENCH_MAPPING)" >&2
  exit 1
fi
pin=()
if command -v taskset > /dev/null; then pin=(taskset -c 0); fi
OMP_NUM_THREADS=1 "${pin[@]}" "$exe" 120 > "$out"
cat "$out"
