# Settings of the two baselines of the evaluation (make eval; e2map_llm_bridge/README.md,
# "Baselines"), read by `python3 -m e2map_llm_bridge.cli obstacle-map|topo-graph --settings`
# and passed by tools/baselines.sh. Every key with its default and meaning is a field of a
# dataclass: obstacle_map -> e2map_llm_bridge.vlmaps.ObstacleMapSettings, topo_graph ->
# e2map_llm_bridge.topo_graph.TopoGraphSettings. Write a key here only to change its default.
#
# obstacle_map (VLMaps: a cell is an obstacle when its feature's best word is an obstacle word)
#   words: [wall, door, table, chair, sofa, refrigerator, counter, shelf, tv, plant, microwave, picture]
#   free_words: [floor, other]   # competing non-obstacle words
#   min_similarity: 0.0          # cosine; an obstacle word scoring lower leaves the cell free
#   unobserved: unknown          # cells without a feature: unknown | free
# topo_graph (LM-Nav: keyframes of the mapping bag with their mean pixel feature)
#   spacing: 0.5                 # m, a new keyframe after this much travel ...
#   angle_deg: 30.0              # deg, ... or this much turning
#   link_radius: 1.0             # m, line-of-sight edges between keyframes (with --map)
#   robot_frame: base_link       # node poses of this tf frame ("" = the camera's)
obstacle_map: {}
topo_graph: {}
