#!/usr/bin/env python3
"""Writes test/bags/danger_sign_event.bag: 6 s of a robot driving up to the chair of the
sample room (config/maps/room/) and meeting a danger sign there, as a rosbag that
`rosbag play --clock` replays under use_sim_time (test/bag_reflection.test).

Run it again only when the scenario changes (the bag is committed):

    source $(make -s env)    # e2map_msgs, e2map_sim and the venv's mujoco
    python3 test/bags/make_event_bag.py [--out test/bags/danger_sign_event.bag]

It needs rosbag's Python API (python3-rosbag, python3-roslz4), numpy, PyYAML and MuJoCo
(PyPI `mujoco`, in the venv); no ROS master. The output is deterministic: fixed stamps from
T0 = 1000 s, no random numbers, the robot placed on a scripted path for every frame
(MuJoCo's offscreen renderer gives the same pixels for the same scene on one machine).
Topics (test/bags/README.md has the full table):

  /tf_static               tf2_msgs/TFMessage     map -> odom, once at T0 (latched)
  /tf                      tf2_msgs/TFMessage     odom -> base_link, 10 Hz
  /odom                    nav_msgs/Odometry      10 Hz
  /camera/rgb/image_raw    sensor_msgs/Image      160x120 rgb8, 5 Hz
  /e2map/event             e2map_msgs/Event       one danger_sign event at T0 + 3 s

/clock is not recorded: rosbag play --clock publishes it from the message times.

The camera frames are renders of the MuJoCo simulator's robot camera (e2map_sim, 0.9 m up,
pitched down 0.17 rad, 58 deg vertical field of view): the room of config/worlds/room.yaml
and the danger sign of config/scenarios/danger_sign.yaml (a yellow panel with a red band on
a post), moved to SIGN_XY in front of the chair. The sign is not in the map.
"""

import argparse
import dataclasses
import math
import os
import sys

import numpy as np
import rosbag
from e2map_msgs.msg import Event
from genpy import Time
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Image
from tf2_msgs.msg import TFMessage

HERE = os.path.dirname(os.path.abspath(__file__))
os.environ.setdefault("MUJOCO_GL", "egl")
try:
    import e2map_sim  # noqa: F401  (the devel space's copy)
except ImportError:  # plain checkout: test/src next to this script
    sys.path.insert(0, os.path.join(HERE, "..", "src"))
from e2map_sim import load_world  # noqa: E402
from e2map_sim.actors import load_actors  # noqa: E402
from e2map_sim.sim import Simulator  # noqa: E402

WORLD = os.path.join(HERE, "..", "..", "config", "worlds", "room.yaml")
SCENARIO = os.path.join(HERE, "..", "..", "config", "scenarios", "danger_sign.yaml")

T0 = 1000  # s, bag start (sim time)
DURATION_NS = 6 * 10**9  # bag length
ODOM_PERIOD_NS = 10**8  # 10 Hz tf + odom
CAMERA_PERIOD_NS = 2 * 10**8  # 5 Hz camera
EVENT_NS = 3 * 10**9  # event at T0 + 3 s

# Motion in the map frame: north (+y) along x = 3.225 m at 0.2 m/s from y = 1.85 m, so the
# robot is at y = 2.45 m, 0.5 m short of the chair's south face (y = 2.95 m), at the event;
# it stops there (the robot halts on an event) and stands still for the last 3 s.
START = (3.225, 1.85, math.pi / 2)
SPEED = 0.2  # m/s
STOP_NS = EVENT_NS
# m, the danger sign: on the floor against the chair's south face (its 0.15 m base touches
# the face at y = 2.95 and the robot's front at the stop, y = 2.65; it does not overlap either)
SIGN_XY = (3.2, 2.80)
EVENT_DISTANCE = 0.5  # m, robot centre to the chair's south face at the event

WIDTH, HEIGHT = 160, 120  # px, the world's camera (config/worlds/room.yaml)


def stamp(ns):
    return Time(T0 + ns // 10**9, ns % 10**9)


def travelled(ns):
    """Distance along the heading [m] at ns after T0."""
    return SPEED * min(ns, STOP_NS) * 1e-9


def speed(ns):
    return SPEED if ns < STOP_NS else 0.0


def robot_map_pose(ns):
    s = travelled(ns)
    x0, y0, yaw = START
    return x0 + s * math.cos(yaw), y0 + s * math.sin(yaw), yaw


def quat(yaw):
    return 0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0)


def transform(parent, child, ns, x, y, yaw):
    t = TransformStamped()
    t.header.stamp = stamp(ns)
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.translation.x, t.transform.translation.y = x, y
    q = t.transform.rotation
    q.x, q.y, q.z, q.w = quat(yaw)
    return t


class SimCamera:
    """The MuJoCo simulator's camera (e2map_sim, in-process, no ROS) in the room of
    config/worlds/room.yaml with the danger sign of config/scenarios/danger_sign.yaml (its
    shape, label and radius) standing at SIGN_XY. The base is placed on the scripted
    approach at each frame's time (set_pose), so the frames match the bagged tf exactly."""

    def __init__(self):
        sign = load_actors(SCENARIO)[0]
        self.sim = Simulator(load_world(WORLD), actors=[dataclasses.replace(sign, position=SIGN_XY)])
        cam = self.sim.world.robot.camera
        if (cam.width, cam.height) != (WIDTH, HEIGHT):
            raise ValueError("%s: camera %dx%d, the bag wants %dx%d" % (WORLD, cam.width, cam.height, WIDTH, HEIGHT))

    def render(self, rx, ry, yaw):
        """rgb8 frame [HEIGHT, WIDTH, 3] of the robot's camera at the base pose (rx, ry, yaw)."""
        self.sim.set_pose(rx, ry, yaw)
        return np.ascontiguousarray(self.sim.render_rgb())

    def close(self):
        self.sim.close()


def image_msg(rgb, ns):
    msg = Image()
    msg.header.stamp = stamp(ns)
    msg.header.frame_id = "camera_rgb_optical_frame"
    msg.height, msg.width = rgb.shape[:2]
    msg.encoding = "rgb8"
    msg.is_bigendian = 0
    msg.step = msg.width * 3
    msg.data = rgb.tobytes()
    return msg


def odom_msg(ns):
    s = travelled(ns)
    o = Odometry()
    o.header.stamp = stamp(ns)
    o.header.frame_id = "odom"
    o.child_frame_id = "base_link"
    o.pose.pose.position.x = s  # odom starts at the robot's start pose, x forward
    o.pose.pose.orientation.w = 1.0
    o.twist.twist.linear.x = speed(ns)
    for i in (0, 7, 14, 21, 28, 35):
        o.pose.covariance[i] = 1e-4
        o.twist.covariance[i] = 1e-4
    return o


def event_msg(ns):
    x, y, yaw = robot_map_pose(ns)
    ev = Event()
    ev.header.stamp = stamp(ns)
    ev.header.frame_id = "map"
    ev.robot_pose.header = ev.header
    ev.robot_pose.pose.position.x, ev.robot_pose.pose.position.y = x, y
    q = ev.robot_pose.pose.orientation
    q.x, q.y, q.z, q.w = quat(yaw)
    ev.event_type = "danger_sign"
    ev.object = "chair"
    ev.object_position.x, ev.object_position.y = SIGN_XY
    ev.distance = EVENT_DISTANCE
    ev.robot_speed = SPEED  # the robot was still driving when it saw the sign
    ev.object_speed = 0.0
    ev.source = "make_event_bag.py"
    return ev


def write_bag(path, compression):
    camera = SimCamera()
    tmp = path + ".tmp"
    with rosbag.Bag(tmp, "w", compression=compression) as bag:
        x0, y0, yaw0 = START
        static = TFMessage(transforms=[transform("map", "odom", 0, x0, y0, yaw0)])
        bag.write(
            "/tf_static",
            static,
            stamp(0),
            connection_header={
                "topic": "/tf_static",
                "type": static._type,
                "md5sum": static._md5sum,
                "message_definition": static._full_text,
                "callerid": "/make_event_bag",
                "latching": "1",
            },
        )
        for ns in range(0, DURATION_NS + 1, ODOM_PERIOD_NS):
            bag.write(
                "/tf", TFMessage(transforms=[transform("odom", "base_link", ns, travelled(ns), 0.0, 0.0)]), stamp(ns)
            )
            bag.write("/odom", odom_msg(ns), stamp(ns))
            if ns % CAMERA_PERIOD_NS == 0 and ns < DURATION_NS:
                bag.write("/camera/rgb/image_raw", image_msg(camera.render(*robot_map_pose(ns)), ns), stamp(ns))
            if ns == EVENT_NS:
                bag.write("/e2map/event", event_msg(ns), stamp(ns))
    camera.close()
    os.replace(tmp, path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=os.path.join(HERE, "danger_sign_event.bag"))
    ap.add_argument("--compression", default="lz4", choices=["lz4", "bz2", "none"])
    args = ap.parse_args()
    write_bag(args.out, args.compression)
    print("wrote %s (%d bytes)" % (args.out, os.path.getsize(args.out)))


if __name__ == "__main__":
    main()
