#!/usr/bin/env bash
# Demo stage 10 (issue 2): e2map_server on the sample room, one scripted event (the robot
# 0.5 m in front of the chair, s_emo = 5) through ~update_emotion, and pictures + numbers of
# the emotion field before and after in results/:
#   emotion_before.png emotion_after.png emotion_update.png emotion_update.json emotion_update.md
# Starts its own ROS master on a free port (roslaunch -p) and stops everything it started.
set -uo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
out="${E2MAP_RESULTS:-$root/results}"
mkdir -p "$out"
if ! command -v roslaunch >/dev/null || ! rospack find e2map_core >/dev/null 2>&1; then
  echo "[10_emotion_server] the workspace is not sourced (source \$(make -s env))" >&2
  exit 1
fi
# rospy and matplotlib come from Debian's python3 (the venv sees them too); a pyenv python3 would not.
if [ -n "${VIRTUAL_ENV:-}" ] && [ -x "$VIRTUAL_ENV/bin/python3" ]; then
  python_bin="$VIRTUAL_ENV/bin/python3"
else
  python_bin=/usr/bin/python3
fi
port="$("$python_bin" -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()')"
export ROS_MASTER_URI="http://127.0.0.1:$port"
export ROS_IP=127.0.0.1
unset ROS_HOSTNAME
export ROS_HOME="${ROS_HOME:-$root/.ros}"
log="$(mktemp -t e2map_demo10.XXXXXX.log)"

# roslaunch in its own process group, so that stopping it takes its nodes and master along.
setsid roslaunch -p "$port" "$root/launch/e2map_server.launch" \
  map:="$root/config/maps/room/room.yaml" objects:="$root/config/maps/room/objects.yaml" \
  output:=log >"$log" 2>&1 &
launch_pid=$!

cleanup() {
  if kill -0 "$launch_pid" 2>/dev/null; then
    kill -INT -- "-$launch_pid" 2>/dev/null
    for _ in $(seq 1 100); do
      kill -0 "$launch_pid" 2>/dev/null || break
      sleep 0.1
    done
    kill -KILL -- "-$launch_pid" 2>/dev/null
  fi
  wait "$launch_pid" 2>/dev/null
}
trap cleanup EXIT

"$python_bin" "$root/test/demo/emotion_snapshot.py" --out "$out" --robot 3.225 2.45 --score 5 \
  --object chair --objects-yaml "$root/config/maps/room/objects.yaml" --timeout 30
status=$?
if [ $status -ne 0 ]; then
  echo "[10_emotion_server] failed; roslaunch log:" >&2
  tail -n 30 "$log" >&2
fi
cleanup
trap - EXIT
rm -f "$log"
exit $status
