# Model settings for the bridge rostests: every role offline; grounding with the hashing
# test encoder of the rostest map (make_test_map.py). Its similarities are ~1.0 for the
# exact object word and below 0.3 for unrelated words, so a 0.5 floor rejects unknowns.
roles:
  goal_selector: {backend: offline}
  event_descriptor: {backend: offline}
  emotion_evaluator: {backend: offline}
grounding:
  encoder: hashing
  neutral_words: [other, floor, wall]
  min_cluster_cells: 4
  min_mean_similarity: 0.5
