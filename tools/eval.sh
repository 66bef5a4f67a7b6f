#!/usr/bin/env bash
# make eval: the paper's Table II (Kim et al. 2024) in the MuJoCo simulator. For every
# scenario x method: a fresh copy of the sample room's E2Map, launch/sim_demo.launch headless
# on a private ROS master, every instruction of the scenario as an episode (the map persists
# across them), then results/eval.json, results/eval.md and results/eval_*.png.
#   SCENARIO=<s>      one scenario (static danger_sign human_wall dynamic_door)
#   METHOD=<m>        one method (e2map vlmaps lm_nav)
#   INSTRUCTIONS=<d>  read <d>/<scenario>.txt instead of config/eval/instructions/
#   BACKEND=openai    real models for all three roles (OPENAI_API_KEY; BASE_URL= for a
#                     compatible server); default offline
#   EPISODES=<n>      only the first n instructions of each scenario (default: all)
#   RTF=<f>           simulator real-time factor (default 3)
#   SEED=<n>          simulator seed, recorded in eval.json (default 0)
#   EVAL_NAME=<n>     write results/<n>/ and results/<n>.{json,md}, results/<n>_*.png
#                     (default eval; the demo's short run uses demo_eval)
#   NOVEL_AUTHORS=0   skip the extra danger-sign run with novel_objects:=authors
#   EVENTS=detected   the event detector's events end episodes and teach the map instead of
#                     the simulator's triggers (which are recorded beside them)
#   DETECTOR=0        with EVENTS=ground_truth: do not run the event detector beside the
#                     triggers (by default it runs, and eval.json gets its precision/recall)
#   LOCALIZATION=mrpt the e2map_localization particle filter publishes map -> odom instead of
#                     the simulator's ground truth; the runner sends /initialpose after each
#                     reset and records the localization error (default ground_truth)
#   ICP_REFINE=1      with LOCALIZATION=mrpt: the localizer reports its ICP-refined pose
#   ODOM_NOISE="[v, w]"  odometry noise [m/s, rad/s] of the simulator (default [0.2, 0.2]
#                     with LOCALIZATION=mrpt, as in the localization rostest; else [0.0, 0.0])
set -uo pipefail
# shellcheck source=enter_env.sh
source "$(dirname "$0")/enter_env.sh"
# shellcheck source=../test/demo/lib.sh
source "$root/test/demo/lib.sh"
demo_require_workspace eval e2map_tests
demo_pick_python

scenarios="${SCENARIO:-static danger_sign human_wall dynamic_door}"
methods="${METHOD:-e2map vlmaps lm_nav}"
instr_dir="${INSTRUCTIONS:-$root/config/eval/instructions}"
backend="${BACKEND:-offline}"
episodes="${EPISODES:-0}"
rtf="${RTF:-3}"
events="${EVENTS:-ground_truth}"
detector="$([ "${DETECTOR:-1}" = 1 ] || [ "$events" = detected ] && echo true || echo false)"
seed="${SEED:-0}"
localization="${LOCALIZATION:-ground_truth}"
odom_noise="${ODOM_NOISE:-$([ "$localization" = mrpt ] && echo "[0.2, 0.2]" || echo "[0.0, 0.0]")}"
name="${EVAL_NAME:-eval}"
out="$root/results/$name"
mkdir -p "$out/maps"
for s in $scenarios; do
  [ -f "$instr_dir/$s.txt" ] || { echo "[eval] $instr_dir/$s.txt: no such instruction file" >&2; exit 2; }
done
case " $methods " in *" vlmaps "*|*" lm_nav "*) bash "$root/tools/baselines.sh" room || exit 1 ;; esac

# run_cell SCENARIO METHOD NAME [launch args...]
run_cell() {
  local s="$1" m="$2" name="$3"
  shift 3
  local map="$out/maps/$name"
  rm -rf "$map" "$out/$name.log" "$out/$name.json" && cp -r "$root/config/maps/room" "$map"
  demo_private_master
  echo "[eval] $name: $s x $m, instructions $instr_dir/$s.txt"
  demo_launch "$out/$name.log" "$root/launch/sim_demo.launch" scenario:="$s" method:="$m" \
    e2map:="$map" instructions:="$instr_dir/$s.txt" reference_goals:="$out/${s}_reference.jsonl" \
    episodes:="$episodes" output:="$out/$name.json" real_time_factor:="$rtf" backend:="$backend" \
    base_url:="${BASE_URL:-}" events:="$events" detector:="$detector" \
    localization:="$localization" odom_noise:="$odom_noise" \
    icp_refine:="$([ "${ICP_REFINE:-0}" = 1 ] && echo true || echo false)" "$@"
  # progress: the runner's line per episode; a cell that hangs is stopped after its budget
  # (tail --pid ends with the launch; killing the subshell alone would leave tail running)
  (tail -n +1 -F --pid="$launch_pid" "$out/$name.log" 2>/dev/null | grep --line-buffered '^\[eval\]') &
  local tailer=$! budget=$((60 + ${EPISODES_BUDGET:-12} * 80))
  local t0=$SECONDS
  while kill -0 "$launch_pid" 2>/dev/null; do
    if ((SECONDS - t0 > budget)); then
      echo "[eval] $name: no end after $budget s, stopping it" >&2
      demo_stop_launch
      break
    fi
    sleep 1
  done
  wait "$launch_pid" 2>/dev/null
  kill "$tailer" 2>/dev/null
  wait "$tailer" 2>/dev/null
  launch_pid=""
  [ -f "$out/$name.json" ] || echo "[eval] $name: no result file, see $out/$name.log" >&2
}

for s in $scenarios; do
  start="$("$python_bin" -c "import sys; sys.path.insert(0, '$root/test/src'); from e2map_sim.actors import scenario_start; print(*scenario_start('$s')[:2])")"
  # the reference goals every method is judged on: the goal selector's goals on the E2Map
  # shellcheck disable=SC2086
  # shellcheck disable=SC2046
  "$python_bin" -m e2map_llm_bridge.cli --backend "$backend" $([ -n "${BASE_URL:-}" ] && echo --base-url "$BASE_URL") \
    goals --jsonl --map "$root/config/maps/room" \
    --start $start < "$instr_dir/$s.txt" > "$out/${s}_reference.jsonl" || true
  for m in $methods; do
    run_cell "$s" "$m" "${s}_${m}" "seed:=$seed"
    if [ "$s" = danger_sign ] && [ "$m" = e2map ] && [ "${NOVEL_AUTHORS:-1}" = 1 ]; then
      run_cell "$s" "$m" "${s}_${m}_authors" novel_objects:=authors
    fi
  done
done
# the run with the other event source, if there is one, goes beside ours in the report
beside=""
if [ "$events" = detected ]; then beside="$root/results/eval.json"; elif [ "$name" = eval ]; then beside="$root/results/eval_detected.json"; fi
"$python_bin" -m e2map_eval.report "$out" --seed "$seed" --backend "$backend" --events "$events" --beside "$beside" \
  --json "$root/results/$name.json" --md "$root/results/$name.md" --plots "$root/results" --prefix "$name"
