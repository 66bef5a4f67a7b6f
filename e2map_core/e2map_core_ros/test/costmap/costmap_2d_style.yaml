# A move_base user's local costmap, written for costmap_2d and loaded unchanged (issue 15):
# footprint as a string, footprint_padding, rolling_window, observation_persistence,
# track_unknown_space. Used by costmap_2d_style.test.
local_costmap:
  global_frame: odom
  robot_base_frame: base_link
  update_frequency: 10.0
  publish_frequency: 5.0
  transform_tolerance: 0.5
  rolling_window: true
  width: 3.0
  height: 3.0
  resolution: 0.05
  track_unknown_space: true
  footprint: "[[0.25, 0.2], [-0.25, 0.2], [-0.25, -0.2], [0.25, -0.2]]"
  footprint_padding: 0.05
  plugins:
    - {name: obstacle_layer, type: "e2map_core/ObstacleLayer"}
    - {name: inflation_layer, type: "e2map_core/InflationLayer"}
  obstacle_layer:
    observation_sources: laser_scan_sensor
    laser_scan_sensor: {sensor_frame: base_link, data_type: LaserScan, topic: scan, marking: true,
                        clearing: true, observation_persistence: 1.0, obstacle_range: 2.5, raytrace_range: 3.0}
  inflation_layer:
    inflation_radius: 0.2
    cost_scaling_factor: 10.0
