#!/usr/bin/env bash
# Benchmark of the e2map_core library (run by tools/bench.sh): writes one JSON object to $1.
#   emotion_full_ms            full emotion field, 400 x 400 grid, 5000 occupied cells, initial sigma (median of 41)
#   emotion_event_update_ms    one 7-cell event incl. the window recompute (median of 41)
#   emotion_speedup_vs_naive   naive per-Gaussian scipy multivariate_normal field (time of a fixed
#                              200-Gaussian subset scaled linearly to all 5000) / emotion_full_ms
#   map_load_ms, map_rss_mb    loading that map with 512-d float16 features on all 160000 cells
#   map_feature_bytes_ratio    RSS the features cost / their float16 size
# Environment: E2MAP_BENCH_CORE = path of the e2map_bench_core executable (found on the
# catkin workspace otherwise).
set -euo pipefail
out="${1:?usage: bench_core.sh <output.json>}"
here="$(cd "$(dirname "$0")" && pwd)"
exe="${E2MAP_BENCH_CORE:-}"
if [ -z "$exe" ]; then
  IFS=: read -r -a prefixes <<< "${CMAKE_PREFIX_PATH:-}"
  for p in "${prefixes[@]}" "$here/../../.devel"; do
    if [ -x "$p/lib/e2map_core/e2map_bench_core" ]; then exe="$p/lib/e2map_core/e2map_bench_core"; break; fi
  done
fi
if [ -z "$exe" ] || [ ! -x "$exe" ]; then
  echo "bench_core: e2map_bench_core not found (build e2map_core first or set E2MAP_BENCH_CORE)" >&2
  exit 1
fi
py=python3
if ! "$py" -c "import numpy, scipy" 2>/dev/null; then py=/usr/bin/python3; fi
work="$(mktemp -d /tmp/e2map_bench_core.XXXXXX)"
trap 'rm -rf "$work"' EXIT

"$exe" prepare "$work" > "$work/prepare.json"
"$exe" field "$work" > "$work/field.json"
"$exe" load "$work/map" > "$work/load_features.json"
"$exe" load "$work/map_plain" > "$work/load_plain.json"
"$py" "$here/naive_field.py" "$work" > "$work/naive.json"

"$py" - "$work" "$out" <<'PY'
import json, sys
work, out = sys.argv[1], sys.argv[2]
r = {}
for name in ("prepare", "field", "naive"):
    with open("%s/%s.json" % (work, name)) as fh:
        r.update(json.load(fh))
with open(work + "/load_features.json") as fh:
    lf = json.load(fh)
with open(work + "/load_plain.json") as fh:
    lp = json.load(fh)
feature_mb = lf["rss_delta_mb"] - lp["rss_delta_mb"]
r["emotion_speedup_vs_naive"] = round(r["emotion_naive_full_ms_est"] / r["emotion_full_ms"], 1)
r["map_load_ms"] = lf["load_ms"]
r["map_load_plain_ms"] = lp["load_ms"]
r["map_rss_mb"] = lf["rss_delta_mb"]
r["map_process_rss_mb"] = lf["rss_loaded_mb"]
r["map_feature_f16_mb"] = round(lf["feature_f16_bytes"] / 2.0 ** 20, 3)
r["map_feature_bytes_ratio"] = round(feature_mb * 2.0 ** 20 / lf["feature_f16_bytes"], 4)
r["map_feature_alloc_ratio"] = round(lf["feature_alloc_bytes"] / lf["feature_f16_bytes"], 4)
with open(out, "w") as fh:
    json.dump(r, fh, indent=2, sort_keys=True)
for k in sorted(r):
    print("  %-36s %s" % (k, r[k]))
PY
