#!/usr/bin/env bash
# Demo stage 40: a short run of the evaluation (make eval, tools/eval.sh): the danger-sign
# scenario for E2Map and VLMaps with the first three instructions, in the MuJoCo simulator on
# real renders, on the persisting map. Writes results/demo_eval.{md,json}, results/demo_eval_*.png
# and results/demo_eval/ (per-episode records); tools/demo.sh adds demo_eval.md to summary.md.
set -uo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
SCENARIO=danger_sign METHOD="e2map vlmaps" EPISODES="${E2MAP_DEMO_EPISODES:-3}" EVAL_NAME=demo_eval \
  NOVEL_AUTHORS=0 bash "$root/tools/eval.sh"
