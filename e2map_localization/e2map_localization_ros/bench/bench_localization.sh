#!/usr/bin/env bash
# Localization benchmark. Writes one JSON object to $1:
#   localization_update_ms                 median of one filter update: 500 particles (fixed
#                                          count), a 360-beam scan (60 beams used, the default
#                                          laser_max_beams), one thread
#   localization_update_ms_360_beams_used  the same with every beam used
#   localization_error_p95_m / _deg        95th percentile error to the ground truth over the
#                                          simulator drive of test/localization_sim.test (global
#                                          localization, then ~47 m with odometry noise)
#   localization_converge_s, localization_tracked_m  from the same drive
# The executable e2map_localization_bench is built by e2map_localization (ROS-free); override
# its location with E2MAP_LOCALIZATION_BENCH.
set -euo pipefail
out="${1:?usage: bench_localization.sh OUTPUT.json [repeats]}"
repeats="${2:-200}"
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
exe="${E2MAP_LOCALIZATION_BENCH:-}"
if [ -z "$exe" ]; then
  IFS=':' read -r -a prefixes <<< "${CMAKE_PREFIX_PATH:-}"
  for p in "${prefixes[@]}"; do
    if [ -x "$p/lib/e2map_localization/e2map_localization_bench" ]; then
      exe="$p/lib/e2map_localization/e2map_localization_bench"
      break
    fi
  done
fi
if [ -z "$exe" ] || [ ! -x "$exe" ]; then
  echo "bench_localization: e2map_localization_bench not found (build, source the workspace)" >&2
  exit 1
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$exe" "$root/config/maps/room/room.yaml" "$repeats" > "$work/update.json"
rostest e2map_localization_ros localization_sim.test results_json:="$work/drive.json" > "$work/rostest.log" 2>&1 || {
  tail -20 "$work/rostest.log" >&2
  echo "bench_localization: the simulator drive failed" >&2
  exit 1
}
python3 - "$work/update.json" "$work/drive.json" "$out.tmp" <<'PY'
import json, sys
merged = {}
for path in sys.argv[1:3]:
    with open(path) as fh:
        merged.update(json.load(fh))
with open(sys.argv[3], "w") as fh:
    json.dump(merged, fh)
PY
mv "$out.tmp" "$out"
cat "$out"
