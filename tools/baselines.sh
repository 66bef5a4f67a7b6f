#!/usr/bin/env bash
# The baselines' artefacts for the sample room (make eval uses them; README "Baselines"):
#   tools/baselines.sh room   VLMaps' obstacle map of config/maps/room -> .build/maps/room_vlmaps/
#                             (obstacles.yaml/.pgm/.json) and LM-Nav's topological graph of the
#                             mapping bag .build/maps/room_mapping.bag -> .build/maps/room_topo/
#                             (graph.json, features.npy); rebuilt only when an input changed.
# Settings: config/baselines.yaml (obstacle_map, topo_graph). Needs the built workspace (make build).
set -euo pipefail
# shellcheck source=enter_env.sh
source "$(dirname "$0")/enter_env.sh"

room() {
  local map="$root/config/maps/room" bag="$root/.build/maps/room_mapping.bag"
  local vlmaps="$root/.build/maps/room_vlmaps" topo="$root/.build/maps/room_topo"
  local settings="$root/config/baselines.yaml" mapping="$root/config/mapping.yaml"
  [ -f "$map/e2map.yaml" ] || { echo "[baselines] no E2Map in $map: run make build first" >&2; exit 1; }
  if [ ! -f "$bag" ]; then  # the room's map is up to date but its bag is gone: record it again
    echo "[baselines] no mapping bag $bag: recording the room again (tools/map.sh room)"
    rm -f "$map/.e2map.sha"
    bash "$root/tools/map.sh" room
  fi
  local src="e2map_llm_bridge/src/e2map_llm_bridge"
  local want
  want="$( (cat "$settings" "$mapping" "$map/e2map.yaml" "$map/.e2map.sha" "$src/vlmaps.py" "$src/topo_graph.py" \
    "$src/baseline_cli.py" "$src/grounding.py" "$src/pixel_encoders.py" \
    e2map_llm_bridge/src/e2map_llm_bridge_ros/topo_bag.py e2map_llm_bridge/src/e2map_llm_bridge_ros/mapping.py \
    2>/dev/null; stat -c '%s %Y' "$bag") | sha256sum | cut -d' ' -f1)"
  if [ -f "$vlmaps/.sha" ] && [ "$(cat "$vlmaps/.sha")" = "$want" ] && [ -f "$vlmaps/obstacles.yaml" ] &&
    [ -f "$topo/.sha" ] && [ "$(cat "$topo/.sha")" = "$want" ] && [ -f "$topo/graph.json" ]; then
    exit 0
  fi
  echo "[baselines] VLMaps obstacle map -> $vlmaps"
  rm -f "$vlmaps/.sha" "$topo/.sha"
  python3 -m e2map_llm_bridge.cli obstacle-map --map "$map" --out "$vlmaps" --settings "$settings"
  echo "$want" > "$vlmaps/.sha"
  echo "[baselines] LM-Nav topological graph -> $topo"
  python3 -m e2map_llm_bridge.cli topo-graph --bag "$bag" --out "$topo" --map "$map" \
    --settings "$settings" --mapping-settings "$mapping"
  echo "$want" > "$topo/.sha"
}

case "${1:-}" in
  room) room ;;
  *)
    echo "usage: tools/baselines.sh room" >&2
    exit 2
    ;;
esac
