#!/usr/bin/env bash
# MPPI benchmark: median time of one full optimisation (2000 x 56 with the default critics,
# and the authors' preset 2000 x 15), single thread. Writes a JSON object to $1.
# The executable e2map_mppi_bench is built by e2map_planner/cmake/mppi.cmake; override its
# location with E2MAP_MPPI_BENCH.
set -euo pipefail
out="${1:?usage: bench_mppi.sh OUTPUT.json [repeats]}"
repeats="${2:-50}"
exe="${E2MAP_MPPI_BENCH:-}"
if [ -z "$exe" ]; then
  IFS=':' read -r -a prefixes <<< "${CMAKE_PREFIX_PATH:-}"
  for p in "${prefixes[@]}"; do
    if [ -x "$p/lib/e2map_planner/e2map_mppi_bench" ]; then
      exe="$p/lib/e2map_planner/e2map_mppi_bench"
      break
    fi
  done
fi
if [ -z "$exe" ] || [ ! -x "$exe" ]; then
  echo "bench_mppi: e2map_mppi_bench not found (build e2map_planner, source the workspace)" >&2
  exit 1
fi
tmp="$(mktemp "${out}.XXXXXX")"
if ! "$exe" "$repeats" > "$tmp"; then
  rm -f "$tmp"
  exit 1
fi
mv "$tmp" "$out"
cat "$out"
