# Ground-truth contacts of the robot with the world at one instant (a simulator publishes
# one message per control step in which contacts exist, and one empty message when they end).
Header header               # frame_id: the frame of the positions (map)
string[] bodies             # instance (body) name touched by the robot, one per contact
string[] labels             # class label of each touched body ("wall", "chair", ...)
geometry_msgs/Point[] positions  # contact point of each contact [m]
float64[] depths            # penetration depth of each contact [m] (>= 0)
