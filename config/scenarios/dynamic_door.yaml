# Dynamic-door scenario of the evaluation (Kim et al. 2024, Table II): the world's hinged door
# (bottom wall, hinge at x 6.15) swings open into the room when the robot comes within 1.75 m
# of it (the authors' value), into the passage along the bottom wall used by routes to the
# plant and the right half of the room. The door is in the map (closed); its swing is
# transient: the reflection widens the emotion of the door frame, the door is not re-mapped.
name: dynamic_door
start: {x: 3.0, y: 1.0, yaw: 0.0}
episode_timeout: 90.0
actors:
  - name: door_swing
    kind: door
    label: door
    event_type: door_opened
    position: [6.6, 0.05]        # m, the door's centre (closed)
    radius: 0.05
    joint: door_hinge
    open_angle: 1.4              # rad, into the room
    speed: 1.0                   # rad/s
    activate_at: [6.6, 0.05]
    activate_within: 1.75        # m, the authors' value
    handle: 0.9                  # handle at 0.81 m from the hinge
    trigger_distance: 0.25       # m, the authors' value (robot front to the door handle)
