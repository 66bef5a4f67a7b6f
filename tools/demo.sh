#!/usr/bin/env bash
# make demo: runs the main job on the embedded offline defaults and writes results/.
# Stages are scripts test/demo/NN_*.sh, run in order; each writes into results/.
set -uo pipefail
# shellcheck source=enter_env.sh
source "$(dirname "$0")/enter_env.sh"
mkdir -p results
status=0
for stage in test/demo/[0-9][0-9]_*.sh; do
  [ -f "$stage" ] || continue
  echo "[demo] $stage"
  bash "$stage" || { echo "[demo] $stage failed"; status=1; }
done
# results/summary.md: every stage's report in one page, in stage order.
{
  echo "# E2Map demo results"
  echo
  echo "Made by \`make demo\` on $(date -u '+%Y-%m-%d %H:%M UTC'); offline model backends."
  for report in results/emotion_update.md results/goal_plans.md results/reflection_loop.md results/demo_eval.md; do
    [ -f "$report" ] || continue
    echo
    sed 's/^#/##/' "$report"
  done
} > results/summary.md
echo "[demo] results/summary.md"
exit $status
