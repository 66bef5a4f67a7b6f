# The experiment room: the single source of the simulator's MuJoCo model
# (test/src/e2map_sim/mjcf.py), the ground truth of the tests (World.ground_truth()) and the
# 2-D sample map config/maps/room/ (tools/make_room_map.py). Schema: config/worlds/README.md.
# Metres and radians, map frame (+x right, +y up, z up, origin at the bottom-left corner).
name: room
size: [8.0, 8.0]
timestep: 0.005            # s, physics step
# Objects in drawing order: a later object covers an earlier one in the 2-D label raster.
# name: unique body name; label: class; center: footprint centre; size: [sx, sy, sz]
# (footprint before yaw, height); z: height of the bottom; yaw: about the centre.
objects:
  - {name: wall_bottom_left, label: wall, center: [3.075, 0.05], size: [6.15, 0.1, 2.5], rgba: [0.85, 0.83, 0.78, 1]}
  - {name: wall_bottom_right, label: wall, center: [7.525, 0.05], size: [0.95, 0.1, 2.5], rgba: [0.85, 0.83, 0.78, 1]}
  - {name: wall_top, label: wall, center: [4.0, 7.95], size: [8.0, 0.1, 2.5], rgba: [0.85, 0.83, 0.78, 1]}
  - {name: wall_left, label: wall, center: [0.05, 4.0], size: [0.1, 8.0, 2.5], rgba: [0.80, 0.82, 0.85, 1]}
  - {name: wall_right, label: wall, center: [7.95, 4.0], size: [0.1, 8.0, 2.5], rgba: [0.80, 0.82, 0.85, 1]}
  # the partition wall a person can stand behind
  - {name: wall_partition, label: wall, center: [5.5, 4.6], size: [0.1, 2.8, 2.0], rgba: [0.70, 0.72, 0.68, 1]}
  # hinged on its left edge (x 6.15); closed at 0 rad, opens into the room (+y) up to 1.6 rad
  - name: door
    label: door
    center: [6.6, 0.05]
    size: [0.9, 0.1, 2.1]
    rgba: [0.55, 0.35, 0.18, 1]
    hinge: {axis: [6.15, 0.05], range: [0.0, 1.6], damping: 5.0}
  # a framed canvas 6 cm deep on the left wall (x 0.10-0.16): its face is a cell column of its own,
  # so the map builder's cells there carry the picture's feature, not the wall's
  - {name: picture, label: picture, center: [0.13, 3.5], size: [0.06, 0.8, 0.6], z: 1.0, rgba: [0.85, 0.25, 0.15, 1]}
  - {name: table, label: table, center: [3.2, 4.2], size: [1.2, 0.8, 0.75], rgba: [0.60, 0.40, 0.22, 1]}
  - {name: chair, label: chair, center: [3.2, 3.2], size: [0.5, 0.5, 0.9], rgba: [0.15, 0.35, 0.75, 1]}
  - {name: sofa, label: sofa, center: [1.4, 6.9], size: [1.8, 0.8, 0.8], rgba: [0.35, 0.60, 0.30, 1]}
  - {name: refrigerator, label: refrigerator, center: [7.45, 7.35], size: [0.7, 0.7, 1.8], rgba: [0.92, 0.94, 0.96, 1]}
  - {name: counter, label: counter, center: [6.4, 7.6], size: [1.2, 0.6, 0.9], rgba: [0.45, 0.45, 0.50, 1]}
  - {name: microwave, label: microwave, center: [6.4, 7.7], size: [0.5, 0.4, 0.3], z: 0.9, rgba: [0.15, 0.15, 0.15, 1]}
  # a monitor on the top wall
  - {name: tv, label: tv, center: [3.6, 7.8], size: [1.0, 0.2, 0.6], z: 0.5, rgba: [0.05, 0.05, 0.08, 1]}
  - {name: plant, label: plant, center: [7.5, 0.6], size: [0.4, 0.4, 1.0], rgba: [0.10, 0.55, 0.15, 1]}
  - {name: shelf, label: shelf, center: [0.5, 0.6], size: [0.6, 0.8, 1.8], rgba: [0.75, 0.60, 0.30, 1]}
floor: {rgba: [0.62, 0.58, 0.52, 1]}
robot:
  # start pose of config/scenarios/danger_sign.yaml
  start: {x: 1.0, y: 1.5, yaw: 0.0}
  radius: 0.2              # m, collision cylinder
  height: 0.4              # m
  limits:                  # differential drive
    v: 0.5                 # m/s, |linear velocity|
    w: 1.5                 # rad/s, |angular velocity|
    a: 1.0                 # m/s^2, |linear acceleration|
    alpha: 3.0             # rad/s^2, |angular acceleration|
  camera:                  # RGB-D + segmentation, registered
    width: 160
    height: 120
    fovy: 58.0             # deg, vertical field of view
    xyz: [0.1, 0.0, 0.9]   # m, camera_link in base_link
    pitch: 0.17            # rad, positive looks down
    near: 0.05             # m
    far: 12.0              # m, depth beyond is NaN
  laser:
    rays: 360              # over 360 deg, counter-clockwise from -pi
    range_min: 0.1
    range_max: 8.0
    xyz: [0.0, 0.0, 0.25]  # m, laser in base_link
