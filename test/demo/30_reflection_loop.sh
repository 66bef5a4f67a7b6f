#!/usr/bin/env bash
# Demo stage 30: the self-reflection loop of the danger-sign scenario (Kim et al. 2024, Sec. IV)
# on the MuJoCo simulator (E2MAP_DEMO_SIM=kinematic: on the kinematic base with the stand-in
# camera). Builds the sample room's E2Map with features (e2map_llm_bridge CLI synth-map),
# starts launch/demo.launch (the simulator with the scenario's danger sign and its camera at
# real-time factor 1, e2map_server, e2map_navigation with D* Lite + MPPI, the LLM bridge with
# offline backends, event_trigger) on a private ROS master,
# runs two episodes of the same instruction on the persisting map (test/demo/reflection_loop.py)
# and writes results/reflection_loop.{md,json,png} and results/reflection_loop_journal/.
# Stops everything it started (process group of roslaunch) on any exit.
set -uo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
out="${E2MAP_RESULTS:-$root/results}"
mkdir -p "$out"
# shellcheck source=lib.sh
source "$root/test/demo/lib.sh"
demo_require_workspace 30_reflection_loop e2map_tests
demo_pick_python
work="$(mktemp -d -t e2map_demo30.XXXXXX)"
scenario="$root/config/scenarios/danger_sign.yaml"
sim="${E2MAP_DEMO_SIM:-mujoco}"
demo_private_master

# shellcheck disable=SC2317  # run by the EXIT trap below
cleanup() {
  demo_stop_launch
  rm -rf "$work"
}
trap cleanup EXIT

echo "[30_reflection_loop] building the room's E2Map with features"
if ! "$python_bin" -m e2map_llm_bridge.cli synth-map --scene "$root/config/maps/room" --out "$work/room_e2map" >"$work/synth.log" 2>&1; then
  echo "[30_reflection_loop] synth-map failed:" >&2
  cat "$work/synth.log" >&2
  exit 1
fi

demo_launch "$work/launch.log" "$root/launch/demo.launch" e2map:="$work/room_e2map" scenario:="$scenario" sim:="$sim" \
  journal:="$work/journal/reflections.jsonl" output:=log

timeout 240 "$python_bin" "$root/test/demo/reflection_loop.py" --out "$out" --scenario "$scenario" \
  --journal "$work/journal/reflections.jsonl" --timeout 90 --sim "$sim"
status=$?
if [ $status -ne 0 ]; then
  echo "[30_reflection_loop] failed (status $status); roslaunch log:" >&2
  tail -n 30 "$work/launch.log" >&2
fi
exit $status
