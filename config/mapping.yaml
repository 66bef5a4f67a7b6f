# Map builder settings (e2map_llm_bridge.map_builder.MappingSettings; the C++ core's fields are
# documented in e2map_core/e2map_core/include/e2map_core/mapping/). Read by the live node
# (launch/mapping.launch, ~settings) and the offline tool (make map, --settings). Any key can be
# overridden: node parameter ~<key>, or --set <key>=<value> on the tool.
mapping:
  # Grid of the E2Map (map frame): cell (0, 0)'s corner at origin, size metres along x and y.
  resolution: 0.05          # m per cell
  origin: [0.0, 0.0]        # m
  size: [8.0, 8.0]          # m (the sample room, config/worlds/room.yaml)
  frame_id: map
  # Pixel features: labels (segmentation label -> all-MiniLM-L6-v2 text embedding, offline)
  # or onnx (a user-supplied dense image encoder + its text encoder, encoder_model: <dir>).
  encoder: labels
  encoder_model: ""
  ignore_labels: [sky]      # labels encoder: pixels of these labels get no feature
  # Depth and geometry
  min_depth: 0.15           # m, closer returns are dropped
  max_depth: 6.0            # m, farther returns are dropped
  pixel_stride: 1           # every n-th pixel in both directions
  voxel_size: 0.05          # m, PCL voxel grid leaf before OctoMap insertion
  octree_resolution: 0.05   # m, OctoMap voxel edge
  band_min_z: 0.05          # m, occupied voxels in [band_min_z, band_max_z] mark their cell occupied
  band_max_z: 1.9           # m (the robot's height)
  carve_free_space: true    # OctoMap ray casting clears the voxels the rays pass through
  morphology_cells: 1       # OpenCV open/close kernel radius on the occupancy [cells], 0 = off
  min_frame_interval: 0.0   # s, skip frames closer in time than this to the last integrated one
