# Loaded over config/costmap.yaml for the baselines of the evaluation that plan without
# emotion (LM-Nav): the same static, obstacle and inflation layers, no emotion layer.
emotion_layer:
  enabled: false
