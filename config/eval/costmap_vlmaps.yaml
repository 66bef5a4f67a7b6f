# Loaded over config/costmap.yaml for the VLMaps baseline of the evaluation: no emotion layer,
# and the static layer reads VLMaps' binary obstacle map (grounded obstacle words,
# `python3 -m e2map_llm_bridge.cli obstacle-map`) instead of e2map_server's occupancy.
# launch/sim_demo.launch sets static_layer/map_file to the obstacle map it is given.
emotion_layer:
  enabled: false
