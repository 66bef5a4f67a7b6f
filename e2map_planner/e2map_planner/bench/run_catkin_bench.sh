#!/usr/bin/env bash
# Shared by the e2map_planner benchmark scripts (bench_*.sh): finds a benchmark executable
# that e2map_planner builds, runs it with the repeat count and writes its JSON output
# atomically (tmp + rename) to the output file, then prints it.
#   run_catkin_bench.sh CALLER EXECUTABLE OVERRIDE OUTPUT.json REPEATS
# CALLER names the calling script in messages; EXECUTABLE is looked up as
# <prefix>/lib/e2map_planner/EXECUTABLE for each prefix of $CMAKE_PREFIX_PATH unless
# OVERRIDE (a path, may be empty) is given.
# Not named bench_*.sh, so tools/bench.sh does not run it as a benchmark of its own.
set -euo pipefail
caller="${1:?usage: run_catkin_bench.sh CALLER EXECUTABLE OVERRIDE OUTPUT.json REPEATS}"
name="${2:?missing EXECUTABLE}"
exe="${3:-}"
out="${4:?missing OUTPUT.json}"
repeats="${5:?missing REPEATS}"
if [ -z "$exe" ]; then
  IFS=':' read -r -a prefixes <<< "${CMAKE_PREFIX_PATH:-}"
  for p in "${prefixes[@]}"; do
    if [ -x "$p/lib/e2map_planner/$name" ]; then
      exe="$p/lib/e2map_planner/$name"
      break
    fi
  done
fi
if [ -z "$exe" ] || [ ! -x "$exe" ]; then
  echo "$caller: $name not found (build e2map_planner, source the workspace)" >&2
  exit 1
fi
tmp="$(mktemp "${out}.XXXXXX")"
if ! "$exe" "$repeats" > "$tmp"; then
  rm -f "$tmp"
  exit 1
fi
mv "$tmp" "$out"
cat "$out"
