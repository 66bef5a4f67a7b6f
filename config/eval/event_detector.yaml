# Parameters of e2map_event_detector in the evaluation (launch/sim_demo.launch loads them over
# the node's defaults): its distances follow the authors' trigger distances, so that its
# events are comparable with the simulator's triggers (0.7 m robot centre to the sign, 0.3 m
# robot front to the person, 0.25 m robot front to the door handle). The node's defaults
# (e2map_event_detector_ros/README.md) are wider, a robot-safety setting; with them, in the
# evaluation's E2Map episodes, the detector fired on 14 encounters that kept more than the
# trigger distance (precision 0.22, recall 0.8 over 40 episodes), e.g. at 0.78 m from the
# opening door and 0.44 m from the standing person.
new_obstacle_clearance: 0.40   # m, footprint edge to an unmapped static object (sign post: 0.62 m centre)
appearance_clearance: 0.25     # m, footprint edge to a just-appeared object (person: 0.25 + 0.2 ~ 0.45 m front to centre)
door_clearance: 0.5            # m, footprint edge to a sweeping door's nearest point
