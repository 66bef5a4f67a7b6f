<!-- Layer plugins of the layered costmap (base class e2map::costmap::Layer); see doc/costmap.md. -->
<library path="lib/libe2map_costmap_layers">
  <class type="e2map::costmap::StaticLayer" base_class_type="e2map::costmap::Layer" name="e2map_core/StaticLayer">
    <description>Occupancy map from a map_server YAML+image file or a nav_msgs/OccupancyGrid topic; sets the costmap geometry.</description>
  </class>
  <class type="e2map::costmap::EmotionLayer" base_class_type="e2map::costmap::Layer" name="e2map_core/EmotionLayer">
    <description>E2Map emotion cost from e2map_server's cost map and its incremental updates, scaled by a weight.</description>
  </class>
  <class type="e2map::costmap::ObstacleLayer" base_class_type="e2map::costmap::Layer" name="e2map_core/ObstacleLayer">
    <description>Marks and clears obstacles from LaserScan and PointCloud2 sources by ray tracing.</description>
  </class>
  <class type="e2map::costmap::VoxelLayer" base_class_type="e2map::costmap::Layer" name="e2map_core/VoxelLayer">
    <description>The obstacle layer on a column voxel grid (3-D clearing, mark_threshold / unknown_threshold), as costmap_2d's voxel layer.</description>
  </class>
  <class type="e2map::costmap::InflationLayer" base_class_type="e2map::costmap::Layer" name="e2map_core/InflationLayer">
    <description>Inflates lethal cells: inscribed radius, then exponential decay up to the inflation radius.</description>
  </class>
</library>
