# Parameters of the rostest costmap (static + emotion + inflation on a 20 x 20 map).
costmap:
  global_frame: map
  robot_base_frame: base_link
  robot_radius: 0.1
  plugins:
    - {name: static_layer, type: "e2map_core/StaticLayer"}
    - {name: emotion_layer, type: "e2map_core/EmotionLayer"}
    - {name: inflation_layer, type: "e2map_core/InflationLayer"}
  emotion_layer:
    weight: 1.0
    map_topic: /e2map_server/cost_map
  inflation_layer:
    inflation_radius: 0.2
    cost_scaling_factor: 10.0
