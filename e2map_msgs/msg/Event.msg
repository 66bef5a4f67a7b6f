# Something happened that the robot should reflect on (collision, near miss, a person stepping out, a door opening).
std_msgs/Header header                # stamp: time of the event t_evt; frame_id: frame of robot_pose (map)
geometry_msgs/PoseStamped robot_pose  # robot pose at t_evt [m, rad], map frame
string event_type                     # one of: collision, near_miss, human_appeared, door_opened, danger_sign, other
string object                         # label of the object involved ("" if unknown), e.g. "door", "person"
geometry_msgs/Point object_position   # position of the object [m], map frame; NaN x if unknown
float32 distance                      # robot-to-object distance at t_evt [m]; NaN if unknown
float32 robot_speed                   # robot speed at t_evt [m/s]; NaN if unknown
float32 object_speed                  # object speed at t_evt [m/s]; NaN if unknown or static
string source                         # who detected it (node name, "simulator", "bumper", "manual")
