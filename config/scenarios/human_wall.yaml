# Human-wall scenario of the evaluation (Kim et al. 2024, Table II): a person waits behind the
# partition wall (x 5.5, y 3.2-6.0, config/worlds/room.yaml) and steps out past its top end into
# the gap between the wall and the kitchen counter once the robot comes within 2.5 m of that
# end. Routes between the left of the room and the kitchen (microwave, refrigerator, counter)
# pass the wall's end. The person is transient: the reflection widens the emotion of the map
# boundary next to where it appeared (the wall's end), never adds the person to the map.
name: human_wall
start: {x: 1.0, y: 5.0, yaw: 0.0}
episode_timeout: 90.0
actors:
  - name: person
    kind: person
    label: person
    event_type: human_appeared
    position: [5.85, 5.55]       # m, hidden behind the partition wall
    radius: 0.2
    path: [[5.85, 6.15], [5.5, 6.3]]  # m, steps out around the wall's end (5.5, 6.0) and stops there
    speed: 1.5                   # m/s
    activate_at: [5.5, 6.0]      # the wall's end
    activate_within: 2.5         # m, robot centre to activate_at
    trigger_distance: 0.3        # m, the authors' value (robot front to the person)
