#!/usr/bin/env bash
# MPPI benchmark: median time of one full optimisation (2000 x 56 with the default critics,
# and the authors' preset 2000 x 15), single thread. Writes a JSON object to $1.
# The executable e2map_mppi_bench is built by e2map_planner/cmake/mppi.cmake; override its
# location with E2MAP_MPPI_BENCH.
set -euo pipefail
out="${1:?usage: bench_mppi.sh OUTPUT.json [repeats]}"
repeats="${2:-50}"
exec bash "$(dirname "$0")/run_catkin_bench.sh" bench_mppi e2map_mppi_bench "${E2MAP_MPPI_BENCH:-}" "$out" "$repeats"
