# dynamic_reconfigure parameters of the costmap layer plugins (included before catkin_package()).
generate_dynamic_reconfigure_options(
  cfg/StaticLayer.cfg
  cfg/EmotionLayer.cfg
  cfg/ObstacleLayer.cfg
  cfg/InflationLayer.cfg
)
