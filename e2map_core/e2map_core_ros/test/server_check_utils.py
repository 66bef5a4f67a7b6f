"""Helpers shared by the e2map_server rostest nodes (no test_ prefix: not a pytest module)."""

import math
import os

import rospy
from e2map_msgs.msg import EmotionGrid
from e2map_msgs.srv import GetEmotion, LoadMap, ResetEmotion, SaveMap, UpdateEmotion
from geometry_msgs.msg import PointStamped, PoseStamped
from nav_msgs.msg import OccupancyGrid

NS = "/e2map_server"
HERE = os.path.dirname(os.path.abspath(__file__))
ROOM_DIR = os.path.normpath(os.path.join(HERE, "..", "..", "..", "config", "maps", "room"))
ROOM_YAML = os.path.join(ROOM_DIR, "room.yaml")
ROOM_OBJECTS = os.path.join(ROOM_DIR, "objects.yaml")

RES = 0.05
SIGMA0 = math.sqrt(8.0) * RES  # m, default initial sigma: sqrt(8) cells at 0.05 m (kDefaultSigma0)
REFERENCE = 1.0 / (2.0 * math.pi * (SIGMA0 / RES) ** 2)  # field value mapped to cost 99


def cell_centre(ix, iy):
    """World coordinates [m] of a room cell centre."""
    return (ix + 0.5) * RES, (iy + 0.5) * RES


class ServerClient(object):
    """Service proxies and topic helpers for one e2map_server."""

    def __init__(self, ns=NS, timeout=20.0):
        self.ns = ns
        for name in ("update_emotion", "reset_emotion", "save_map", "load_map", "get_emotion"):
            rospy.wait_for_service(ns + "/" + name, timeout=timeout)
        self.update = rospy.ServiceProxy(ns + "/update_emotion", UpdateEmotion)
        self.reset = rospy.ServiceProxy(ns + "/reset_emotion", ResetEmotion)
        self.save = rospy.ServiceProxy(ns + "/save_map", SaveMap)
        self.load = rospy.ServiceProxy(ns + "/load_map", LoadMap)
        self.get = rospy.ServiceProxy(ns + "/get_emotion", GetEmotion)

    def update_at(self, x, y, score, obj="", frame="map", z=0.0):
        pose = PoseStamped()
        pose.header.frame_id = frame
        pose.pose.position.x = x
        pose.pose.position.y = y
        pose.pose.position.z = z
        pose.pose.orientation.w = 1.0
        return self.update(robot_pose=pose, score=score, object=obj)

    def get_at(self, x, y, frame="map"):
        p = PointStamped()
        p.header.frame_id = frame
        p.point.x = x
        p.point.y = y
        return self.get(point=p)

    def cost_map(self, timeout=5.0):
        """The full cost map as a late subscriber receives it."""
        return rospy.wait_for_message(self.ns + "/cost_map", OccupancyGrid, timeout=timeout)

    def emotion(self, timeout=5.0):
        return rospy.wait_for_message(self.ns + "/emotion", EmotionGrid, timeout=timeout)

    def occupancy(self, timeout=5.0):
        return rospy.wait_for_message(self.ns + "/occupancy", OccupancyGrid, timeout=timeout)


class Recorder(object):
    """Keeps every message of a topic (for 'nothing was published' checks)."""

    def __init__(self, topic, msg_type):
        self.msgs = []
        self.sub = rospy.Subscriber(topic, msg_type, self.msgs.append, queue_size=50)

    def wait_connected(self, timeout=5.0):
        end = rospy.get_time() + timeout
        while self.sub.get_num_connections() == 0 and rospy.get_time() < end:
            rospy.sleep(0.02)
        return self.sub.get_num_connections() > 0

    def wait_count(self, n, timeout=5.0):
        end = rospy.get_time() + timeout
        while len(self.msgs) < n and rospy.get_time() < end:
            rospy.sleep(0.02)
        return len(self.msgs) >= n

    def close(self):
        self.sub.unregister()


def apply_update(grid_data, width, update):
    """grid_data (list) with an OccupancyGridUpdate written into it."""
    out = list(grid_data)
    k = 0
    for r in range(update.height):
        row = (update.y + r) * width + update.x
        for c in range(update.width):
            out[row + c] = update.data[k]
            k += 1
    return out


def write_pgm_map(directory, name, width, height, value=254):
    """A map_server YAML + P5 PGM of one grey value (254 free) in directory."""
    pgm = os.path.join(directory, name + ".pgm")
    with open(pgm, "wb") as f:
        f.write(b"P5\n%d %d\n255\n" % (width, height))
        f.write(bytes([value]) * (width * height))
    yml = os.path.join(directory, name + ".yaml")
    with open(yml, "w") as f:
        f.write(
            "image: %s.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n" % name
        )
    return yml
