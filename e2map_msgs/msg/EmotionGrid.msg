# The raw emotion field E(x) of an E2Map (Kim et al. 2024, Eq. 1), unscaled.
# Row-major like nav_msgs/OccupancyGrid: data[iy * info.width + ix], cell (0,0) at info.origin.
std_msgs/Header header        # frame_id: the map frame; stamp: time of the last change
nav_msgs/MapMetaData info     # resolution [m/cell], width/height [cells], origin [m, map frame]
float32 max_value             # normalisation constant used for the cost map [field units]; fixed per map
float32[] data                # E(x) at each cell centre [dimensionless density sum]; 0 where no Gaussian reaches
