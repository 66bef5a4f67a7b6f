# One goal produced by the goal selector from a goal API call.
string api                            # go_to, go_left_of, go_right_of, go_top_of, go_bottom_of or go_between
string[] objects                      # object words as the instruction names them (1, or 2 for go_between)
geometry_msgs/PoseStamped pose        # goal pose [m, rad], map frame
geometry_msgs/Point[] object_centroids # centroid of each grounded object [m], map frame
