# Parameters of the e2map_server node (e2map_core/README.md has the full table).
# Loaded into the node's private namespace by launch/e2map_server.launch.

# Map to serve: an E2Map directory or a map_server .yaml. The launch file sets it (arg map).
# map: ""
frame_id: map               # frame of the served grids; robot poses in other frames are transformed by tf2
tf_timeout: 0.2             # s, how long update_emotion waits for a transform into frame_id
publish_occupancy: true     # also publish ~occupancy (latched nav_msgs/OccupancyGrid, 0/100/-1)
autosave: false             # save the map after every accepted update_emotion / reset_emotion
autosave_path: ""           # E2Map directory for autosave; "" = the loaded E2Map directory
                            # (a map_server .yaml start needs an explicit autosave_path)
novel_objects: merge        # merge: an event's object not in the map is merged from the request's
                            # object_points (new label, ~occupancy republished) and its own Gaussians
                            # widen; the request's anchor picks the boundary. authors: the authors'
                            # code, the boundary cells nearest the robot (points, label, anchor ignored)
max_object_points: 2000     # update_emotion refuses a request with more object_points

# Emotion parameters (Kim et al. 2024). Unset keys keep the values in the map's e2map.yaml
# header (or the library defaults for a map_server .yaml). Uncomment to override.
# The node publishes the values in effect back as ~emotion/* with ~emotion/ready: true.
# emotion:
  # sigma0: 0.1414213562    # m, initial sigma of every Gaussian: the authors' Sigma_0 = 8 I cells^2,
                            # i.e. sqrt(8) cells at 0.05 m/cell (kDefaultSigma0, emotion_field.hpp)
  # threshold: 1.0e-4       # truncation threshold of a Gaussian's value
  # temperature: 0.05       # T of the Weber-Fechner rule, factor = log(score / T)
  # sigma_max: 1.0          # m, cap on a widened sigma
  # rule: weber_fechner     # or linear (factor = 1 + score / T)
  # neighbours: 3           # n boundary cells on each side of the nearest one
  # score_min: 2.0          # smallest accepted s_emo
  # score_max: 6.0          # largest accepted s_emo
