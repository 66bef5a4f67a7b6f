#!/usr/bin/env bash
# Side-by-side check of the detector against the simulator's ground-truth trigger, without
# changing the loop: launch/demo.launch (its event_trigger publishes /e2map/event and drives the
# reflections) plus the e2map_event_detector node publishing on /e2map/event_detected only; two
# reflection-loop episodes of the danger-sign scenario (test/demo/reflection_loop.py). Writes
# OUT/{trigger,detector}_events.txt (rostopic echo of each topic) and the loop's report.
#   bash e2map_event_detector/e2map_event_detector_ros/bench/compare_with_trigger.sh [OUT] [SCENARIO]
set -o pipefail
root="$(cd "$(dirname "$0")/../../.." && pwd)"
out="${1:-$root/results/event_detector_compare}"
scenario="${2:-$root/config/scenarios/danger_sign.yaml}"
mkdir -p "$out"
cd "$root" || exit 1
# shellcheck source=/dev/null
source "$(make -s env)"
export python_bin=python3
# shellcheck source=../../../test/demo/lib.sh
source "$root/test/demo/lib.sh"
demo_private_master
work="$(mktemp -d -t e2map_detect_compare.XXXXXX)"
pids=()
# shellcheck disable=SC2317  # run by the EXIT trap below
cleanup() {
  for p in "${pids[@]}"; do kill -INT -- "-$p" 2>/dev/null; done
  demo_stop_launch
  rm -rf "$work"
}
trap cleanup EXIT
mkdir -p "$work/room_e2map"
cp "$root"/config/maps/room/{e2map.yaml,occupancy.yaml,occupancy.pgm,features.npy,feature_cells.npy,emotion.npy,emotion_cells.npy,labels.npy} "$work/room_e2map/"
demo_launch "$out/launch.log" "$root/launch/demo.launch" e2map:="$work/room_e2map" scenario:="$scenario" sim:=mujoco \
  journal:="$work/journal/reflections.jsonl" output:=log
sleep 5
setsid roslaunch -p "$port" e2map_event_detector_ros event_detector.launch event_topic:=/e2map/event_detected \
  output:=log >"$out/detector.log" 2>&1 &
pids+=($!)
setsid rostopic echo /e2map/event >"$out/trigger_events.txt" 2>&1 &
pids+=($!)
setsid rostopic echo /e2map/event_detected >"$out/detector_events.txt" 2>&1 &
pids+=($!)
timeout 240 python3 "$root/test/demo/reflection_loop.py" --out "$out" --scenario "$scenario" \
  --journal "$work/journal/reflections.jsonl" --timeout 90 --sim mujoco
status=$?
sleep 1
echo "[compare] trigger events: $(grep -c event_type "$out/trigger_events.txt"), detector events: $(grep -c event_type "$out/detector_events.txt")"
exit $status
