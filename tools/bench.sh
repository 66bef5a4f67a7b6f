#!/usr/bin/env bash
# Runs every benchmark of the stack and merges their figures into results/bench.json.
# Each part provides a script [<folder>/]<package>/bench/bench_<part>.sh (or .py) that writes
# one JSON object (figure name -> number) to the file given as its first argument.
# Then tools/bench_report.py checks every figure against tools/bench_targets.yaml, prints the
# table and writes results/bench.md (tools/bench_docs.py copies it into the READMEs).
# Exit status non-zero when a script fails or a correctness check fails (a figure below its
# speed target is reported, not fatal).
set -uo pipefail
# shellcheck source=enter_env.sh
source "$(dirname "$0")/enter_env.sh"
mkdir -p results/bench
rm -f results/bench/*.json
status=0
for script in */bench/bench_*.sh */bench/bench_*.py */*/bench/bench_*.sh */*/bench/bench_*.py; do
  [ -f "$script" ] || continue
  part="$(basename "$(dirname "$(dirname "$script")")")_$(basename "$script" | sed 's/\.[a-z]*$//')"
  echo "[bench] $script"
  case "$script" in
    *.py) python3 "$script" "results/bench/$part.json" || status=1 ;;
    *) bash "$script" "results/bench/$part.json" || status=1 ;;
  esac
done
python3 - <<'PY'
import glob, json
merged = {}
for f in sorted(glob.glob("results/bench/*.json")):
    with open(f) as fh:
        merged.update(json.load(fh))
with open("results/bench.json", "w") as fh:
    json.dump(merged, fh, indent=2, sort_keys=True)
PY
python3 tools/bench_report.py results/bench.json tools/bench_targets.yaml results/bench.md || status=1
exit $status
