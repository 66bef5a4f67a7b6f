#!/usr/bin/env bash
# make demo: runs the main job on the embedded offline defaults and writes results/.
# Stages are scripts test/demo/NN_*.sh, run in order; each writes into results/.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
# ROS's setup scripts read unset variables: source them without -u.
set +u
# shellcheck disable=SC1091
source tools/env.sh
set -u
mkdir -p results
status=0
for stage in test/demo/[0-9][0-9]_*.sh; do
  [ -f "$stage" ] || continue
  echo "[demo] $stage"
  bash "$stage" || { echo "[demo] $stage failed"; status=1; }
done
exit $status
