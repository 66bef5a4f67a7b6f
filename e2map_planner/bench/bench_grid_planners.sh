#!/usr/bin/env bash
# Grid planner benchmark: D* Lite first plan and repairs vs A* from scratch, OMPL RRT*, on a
# 500 x 500 map with 15 % obstacles (fixed seed). Writes one JSON object to $1.
# The executable e2map_grid_planners_bench is built by e2map_planner/cmake/grid_planners.cmake;
# override its location with E2MAP_GRID_PLANNERS_BENCH.
set -euo pipefail
out="${1:?usage: bench_grid_planners.sh OUTPUT.json [repeats]}"
repeats="${2:-5}"
exe="${E2MAP_GRID_PLANNERS_BENCH:-}"
if [ -z "$exe" ]; then
  IFS=':' read -r -a prefixes <<< "${CMAKE_PREFIX_PATH:-}"
  for p in "${prefixes[@]}"; do
    if [ -x "$p/lib/e2map_planner/e2map_grid_planners_bench" ]; then
      exe="$p/lib/e2map_planner/e2map_grid_planners_bench"
      break
    fi
  done
fi
if [ -z "$exe" ] || [ ! -x "$exe" ]; then
  echo "bench_grid_planners: e2map_grid_planners_bench not found (build e2map_planner, source the workspace)" >&2
  exit 1
fi
tmp="$(mktemp "${out}.XXXXXX")"
if ! "$exe" "$repeats" > "$tmp"; then
  rm -f "$tmp"
  exit 1
fi
mv "$tmp" "$out"
cat "$out"
