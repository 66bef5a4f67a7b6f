# Danger-sign scenario (Kim et al. 2024, Sec. IV) on the sample room (config/maps/room/).
# A danger sign is placed after mapping: it is NOT in the map, so the planner learns about it
# only through the emotion update of the self-reflection after the event. Read by
# test/nodes/event_trigger.py, test/nodes/fake_camera.py, the MuJoCo simulator (its actors
# become bodies: test/src/e2map_sim/actors.py) and the episode runner
# (test/python/e2map_loop_runner.py); test/doc/system.md explains every key.
name: danger_sign
instruction: "Go to the bottom side of the chair, then the picture."
# Start pose of every episode in the map frame [m, m, rad]; launch/demo.launch starts the
# simulated base here (its args x, y, yaw have the same defaults) and the runner drives back
# here between episodes.
start: {x: 1.0, y: 1.5, yaw: 0.0}
episodes: 2                  # episodes with the same instruction on the persisting map
episode_timeout: 60.0        # s (ROS time) per episode
latch: once                  # once: each actor fires at most once per episode (re-armed by ~reset); cooldown
cooldown: 5.0                # s, only with latch: cooldown
actors:
  - name: danger_sign
    # m, map frame: on the floor in front of the left wall, 0.83 m below-right of the picture
    # goal. The first path to the picture passes it at ~0.6 m; at the event the wall is the
    # obstacle nearest to the robot, so the reflection widens the wall's emotion towards the
    # robot, across the sign (the sign itself is not in the map).
    position: [0.45, 2.15]
    radius: 0.15             # m, footprint (the simulator's sign base; not an obstacle of the map)
    trigger_distance: 0.7    # m, robot centre to sign centre (the authors' trigger distance)
    event_type: danger_sign  # e2map_msgs/Event event_type
    label: danger sign       # e2map_msgs/Event object
