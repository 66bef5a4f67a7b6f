#!/usr/bin/env bash
# Grid planner benchmark: D* Lite first plan and repairs vs A* from scratch, OMPL RRT*, on a
# 500 x 500 map with 15 % obstacles (fixed seed). Writes one JSON object to $1.
# The executable e2map_grid_planners_bench is built by e2map_planner/cmake/grid_planners.cmake;
# override its location with E2MAP_GRID_PLANNERS_BENCH.
set -euo pipefail
out="${1:?usage: bench_grid_planners.sh OUTPUT.json [repeats]}"
repeats="${2:-5}"
exec bash "$(dirname "$0")/run_catkin_bench.sh" bench_grid_planners e2map_grid_planners_bench "${E2MAP_GRID_PLANNERS_BENCH:-}" "$out" "$repeats"
