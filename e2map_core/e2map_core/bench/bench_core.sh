#!/usr/bin/env bash
# Benchmark of the e2map_core library (run by tools/bench.sh): writes one JSON object to $1.
#   emotion_full_ms            full emotion field, 400 x 400 grid, 5000 occupied cells, initial sigma (median of 41)
#   emotion_event_update_ms    one 7-cell event incl. the window recompute (median of 41)
#   emotion_speedup_vs_authors the authors' method (authors_field.py: one SciPy multivariate normal
#                              per occupied cell on its truncation window, all 5000 timed, fed our
#                              Gaussians) / emotion_full_ms
#   emotion_speedup_vs_numpy   the same windowed field vectorised in NumPy / our full field, both
#                              the fastest of 41 runs after one warm-up (emotion_numpy_min_ms /
#                              emotion_full_min_ms): on a shared machine other processes only ever
#                              add time, and the 41 C++ runs (~40 ms in all) meet a burst of load
#                              very differently from the 41 NumPy runs (~2.5 s), so the median
#                              ratio measures the load; the minima measure the two codes
#   emotion_*_check_max_rel_err both baselines against our field (max |diff| / max E)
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
"$py" "$here/authors_field.py" "$work" > "$work/authors.json"

"$py" - "$work" "$out" <<'PY'
import json, sys
work, out = sys.argv[1], sys.argv[2]
r = {}
for name in ("prepare", "field", "authors"):
    with open("%s/%s.json" % (work, name)) as fh:
        r.update(json.load(fh))
with open(work + "/load_features.json") as fh:
    lf = json.load(fh)
with open(work + "/load_plain.json") as fh:
    lp = json.load(fh)
feature_mb = lf["rss_delta_mb"] - lp["rss_delta_mb"]
r["emotion_speedup_vs_authors"] = round(r["emotion_authors_ms"] / r["emotion_full_ms"], 1)
r["emotion_speedup_vs_numpy"] = round(r["emotion_numpy_min_ms"] / r["emotion_full_min_ms"], 1)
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
