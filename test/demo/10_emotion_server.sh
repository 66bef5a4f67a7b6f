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
# shellcheck source=lib.sh
source "$root/test/demo/lib.sh"
demo_require_workspace 10_emotion_server e2map_core_ros
demo_pick_python
demo_private_master
log="$(mktemp -t e2map_demo10.XXXXXX.log)"

demo_launch "$log" "$root/launch/e2map_server.launch" \
  map:="$root/config/maps/room/room.yaml" objects:="$root/config/maps/room/objects.yaml" output:=log
trap demo_stop_launch EXIT

"$python_bin" "$root/test/demo/emotion_snapshot.py" --out "$out" --robot 3.225 2.45 --score 5 \
  --object chair --objects-yaml "$root/config/maps/room/objects.yaml" --timeout 30
status=$?
if [ $status -ne 0 ]; then
  echo "[10_emotion_server] failed; roslaunch log:" >&2
  tail -n 30 "$log" >&2
fi
demo_stop_launch
trap - EXIT
rm -f "$log"
exit $status
