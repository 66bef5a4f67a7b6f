# The layered costmap of the e2map_navigation node, loaded into ~costmap by
# launch/navigation.launch (e2map_core/README.md has every parameter).
# The paper's configuration (Kim et al. 2024, Sec. III-C): the static map, the E2Map emotion
# cost and inflation; the obstacle layer is listed but disabled.
global_frame: map
robot_base_frame: base_link
transform_tolerance: 0.3        # s, oldest robot pose accepted
track_unknown_space: false      # master default 0 (free) instead of 255 (unknown)
robot_radius: 0.18              # m (or footprint: [[x, y], ...] in m)
publish_costmap: true           # ~costmap/costmap (nav_msgs/OccupancyGrid, 0..100) when subscribed

plugins:
  - {name: static_layer, type: "e2map_core/StaticLayer"}
  - {name: emotion_layer, type: "e2map_core/EmotionLayer"}
  - {name: obstacle_layer, type: "e2map_core/ObstacleLayer"}
  - {name: inflation_layer, type: "e2map_core/InflationLayer"}

static_layer:
  enabled: true
  map_file: ""                    # map_server .yaml; "" = subscribe map_topic
  map_topic: /e2map_server/occupancy  # e2map_server's latched occupancy grid (0/100/-1)
  first_map_only: false
  trinary_costmap: true
  lethal_cost_threshold: 100

emotion_layer:
  enabled: true
  map_topic: /e2map_server/cost_map            # 0..99 emotion, 100 occupied, -1 unknown
  update_topic: /e2map_server/cost_map_updates # changed windows only
  weight: 4.0                     # cost = min(252, round(c * 252 / 99 * weight)). 4, not 1: on the
                                  # sample room the initial free-space emotion peaks at 38/99 and one
                                  # update widens 7 Gaussians of weight ~1/36, so with 1 the first event
                                  # barely moved the path (make eval, README "Evaluation": 2.5 left the
                                  # door at +0.05 m over its trigger, 6 stalled goals beside the counter)
  track_unknown: false            # -1 leaves the master cell untouched

obstacle_layer:
  enabled: false                  # off in the paper's configuration
  combination_method: 1           # 0 overwrite, 1 maximum
  observation_sources: scan
  obstacle_range: 2.5             # m
  raytrace_range: 3.0             # m
  scan: {topic: scan, data_type: LaserScan, marking: true, clearing: true, inf_is_valid: false,
         min_obstacle_height: -0.5, max_obstacle_height: 2.0}

# A short inflation: the robot keeps a margin from walls, while the graded cost around
# objects comes from the emotion layer (E2Map's point: the widened emotion after an event
# pushes the path away, not a uniform inflation that would mask it).
inflation_layer:
  enabled: true
  inflation_radius: 0.35          # m
  cost_scaling_factor: 10.0       # 1/m
