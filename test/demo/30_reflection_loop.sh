#!/usr/bin/env bash
# Demo stage 30: the self-reflection loop of the danger-sign scenario (Kim et al. 2024, Sec. IV)
# on the kinematic base. Builds the sample room's E2Map with features (e2map_llm_bridge CLI
# synth-map), starts launch/demo.launch (e2map_server, e2map_navigation with D* Lite + MPPI,
# the LLM bridge with offline backends, event_trigger, stand-in camera) on a private ROS master,
# runs two episodes of the same instruction on the persisting map (test/demo/reflection_loop.py)
# and writes results/reflection_loop.{md,json,png} and results/reflection_loop_journal/.
# Stops everything it started (process group of roslaunch) on any exit.
set -uo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
out="${E2MAP_RESULTS:-$root/results}"
mkdir -p "$out"
if ! command -v roslaunch >/dev/null || ! rospack find e2map_tests >/dev/null 2>&1; then
  echo "[30_reflection_loop] the workspace is not sourced (source \$(make -s env))" >&2
  exit 1
fi
# rospy and matplotlib come from Debian's python3 (the venv sees them too); a pyenv python3 would not.
if [ -n "${VIRTUAL_ENV:-}" ] && [ -x "$VIRTUAL_ENV/bin/python3" ]; then
  python_bin="$VIRTUAL_ENV/bin/python3"
else
  python_bin=/usr/bin/python3
fi
work="$(mktemp -d -t e2map_demo30.XXXXXX)"
scenario="$root/config/scenarios/danger_sign.yaml"
port="$("$python_bin" -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()')"
export ROS_MASTER_URI="http://127.0.0.1:$port"
export ROS_IP=127.0.0.1
unset ROS_HOSTNAME
export ROS_HOME="${ROS_HOME:-$root/.ros}"
launch_pid=""

cleanup() {
  if [ -n "$launch_pid" ] && kill -0 "$launch_pid" 2>/dev/null; then
    kill -INT -- "-$launch_pid" 2>/dev/null
    for _ in $(seq 1 100); do
      kill -0 "$launch_pid" 2>/dev/null || break
      sleep 0.1
    done
    kill -KILL -- "-$launch_pid" 2>/dev/null
    wait "$launch_pid" 2>/dev/null
  fi
  rm -rf "$work"
}
trap cleanup EXIT

echo "[30_reflection_loop] building the room's E2Map with features"
if ! "$python_bin" -m e2map_llm_bridge.cli synth-map --scene "$root/config/maps/room" --out "$work/room_e2map" >"$work/synth.log" 2>&1; then
  echo "[30_reflection_loop] synth-map failed:" >&2
  cat "$work/synth.log" >&2
  exit 1
fi

# roslaunch in its own process group, so that stopping it takes its nodes and master along.
setsid roslaunch -p "$port" "$root/launch/demo.launch" e2map:="$work/room_e2map" scenario:="$scenario" \
  journal:="$work/journal/reflections.jsonl" output:=log >"$work/launch.log" 2>&1 &
launch_pid=$!

timeout 240 "$python_bin" "$root/test/demo/reflection_loop.py" --out "$out" --scenario "$scenario" \
  --journal "$work/journal/reflections.jsonl" --timeout 90
status=$?
if [ $status -ne 0 ]; then
  echo "[30_reflection_loop] failed (status $status); roslaunch log:" >&2
  tail -n 30 "$work/launch.log" >&2
fi
exit $status
