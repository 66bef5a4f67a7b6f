#!/usr/bin/env python3
"""Writes test/bags/danger_sign_event.bag: 6 s of a robot driving up to the chair of the
sample room (config/maps/room/) and meeting a danger sign there, as a rosbag that
`rosbag play --clock` replays under use_sim_time (test/bag_reflection.test).

Run it again only when the scenario changes (the bag is committed):

    /usr/bin/python3 test/bags/make_event_bag.py [--out test/bags/danger_sign_event.bag]

It needs rosbag's Python API (python3-rosbag, python3-roslz4), numpy and PyYAML; no ROS
master. The output is deterministic: fixed stamps from T0 = 1000 s, no random numbers,
frames drawn with numpy only. Topics (test/bags/README.md has the full table):

  /tf_static               tf2_msgs/TFMessage     map -> odom, once at T0 (latched)
  /tf                      tf2_msgs/TFMessage     odom -> base_link, 10 Hz
  /odom                    nav_msgs/Odometry      10 Hz
  /camera/rgb/image_raw    sensor_msgs/Image      160x120 rgb8, 5 Hz
  /e2map/event             e2map_msgs/Event       one danger_sign event at T0 + 3 s

/clock is not recorded: rosbag play --clock publishes it from the message times.

The camera frames are a stand-in until a simulator renders real ones: a top-down view of
the occupancy map around the robot (north up, 2 cm per pixel), the chair box in brown,
a yellow warning triangle in front of the chair and the robot as a blue disk.
"""

import argparse
import math
import os

import numpy as np
import rosbag
import yaml
from e2map_msgs.msg import Event
from genpy import Time
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Image
from tf2_msgs.msg import TFMessage

from e2map_llm_bridge.defaults import ROBOT_RADIUS  # m, as config/costmap.yaml robot_radius

HERE = os.path.dirname(os.path.abspath(__file__))
ROOM = os.path.join(HERE, "..", "..", "config", "maps", "room")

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
SIGN_XY = (3.2, 2.75)  # m, the danger sign: on the floor in front of the chair
EVENT_DISTANCE = 0.5  # m, robot centre to the chair's south face at the event

WIDTH, HEIGHT = 160, 120  # px
PIXEL = 0.02  # m per pixel of the top-down view
LOOK_AHEAD = 0.6  # m, view centre ahead of the robot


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


def read_pgm(path):
    with open(path, "rb") as f:
        data = f.read()
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos : pos + 1].isspace():
            pos += 1
        if data[pos : pos + 1] == b"#":
            pos = data.index(b"\n", pos)
            continue
        end = pos
        while not data[end : end + 1].isspace():
            end += 1
        fields.append(data[pos:end])
        pos = end
    if fields[0] != b"P5" or int(fields[3]) > 255:
        raise ValueError("%s: expected an 8-bit binary PGM (P5)" % path)
    w, h = int(fields[1]), int(fields[2])
    img = np.frombuffer(data[pos + 1 : pos + 1 + w * h], np.uint8)
    if img.size != w * h:
        raise ValueError("%s: short PGM (%d of %d pixels)" % (path, img.size, w * h))
    return img.reshape(h, w)


class Renderer:
    """Top-down RGB view of the room around the robot (north up)."""

    def __init__(self, room):
        with open(os.path.join(room, "room.yaml")) as f:
            meta = yaml.safe_load(f)
        with open(os.path.join(room, "objects.yaml")) as f:
            self.objects = yaml.safe_load(f)["objects"]
        pgm = read_pgm(os.path.join(room, meta["image"]))
        self.res = float(meta["resolution"])
        self.origin = meta["origin"][:2]
        occ = (255 - pgm.astype(np.float64)) / 255.0  # negate 0
        grid = np.full(pgm.shape, 2, np.uint8)  # unknown
        grid[occ < meta["free_thresh"]] = 0
        grid[occ > meta["occupied_thresh"]] = 1
        self.grid = grid[::-1]  # row iy = map y (PGM rows run from the top)
        self.palette = np.array([[225, 225, 225], [40, 40, 40], [128, 128, 128]], np.uint8)

    def render(self, rx, ry, yaw):
        cx = rx + LOOK_AHEAD * math.cos(yaw)
        cy = ry + LOOK_AHEAD * math.sin(yaw)
        cols = np.arange(WIDTH)
        rows = np.arange(HEIGHT)
        px = cx + (cols - (WIDTH - 1) / 2.0) * PIXEL  # x of each column
        py = cy - (rows - (HEIGHT - 1) / 2.0) * PIXEL  # y of each row (top = north)
        X, Y = np.meshgrid(px, py)
        ix = np.floor((X - self.origin[0]) / self.res).astype(int)
        iy = np.floor((Y - self.origin[1]) / self.res).astype(int)
        inside = (ix >= 0) & (iy >= 0) & (ix < self.grid.shape[1]) & (iy < self.grid.shape[0])
        cell = np.full(X.shape, 2, np.uint8)
        cell[inside] = self.grid[iy[inside], ix[inside]]
        img = self.palette[cell]
        for obj in self.objects:
            if obj["name"] != "chair":
                continue
            (ox, oy), (sx, sy) = obj["center"], obj["size"]
            box = (abs(X - ox) <= sx / 2.0) & (abs(Y - oy) <= sy / 2.0)
            img[box] = (140, 90, 40)
        # the warning triangle (0.30 m sides, apex north) with a dark border and a "!"
        sx, sy = SIGN_XY
        a = 0.30
        hgt = a * math.sqrt(3.0) / 2.0
        u, v = X - sx, Y - (sy - hgt / 3.0)  # v from the base
        tri = (v >= 0.0) & (v <= hgt) & (np.abs(u) <= (hgt - v) / math.sqrt(3.0))
        inner = (v >= 0.02) & (v <= hgt - 0.04) & (np.abs(u) <= (hgt - 0.04 - v) / math.sqrt(3.0))
        img[tri] = (20, 20, 20)
        img[inner] = (250, 200, 0)
        bar = inner & (np.abs(u) <= 0.02) & (((v >= 0.09) & (v <= 0.19)) | ((v >= 0.04) & (v <= 0.07)))
        img[bar] = (20, 20, 20)
        # the robot, with a white line along its heading
        disk = (X - rx) ** 2 + (Y - ry) ** 2 <= ROBOT_RADIUS**2
        img[disk] = (30, 80, 200)
        along = (X - rx) * math.cos(yaw) + (Y - ry) * math.sin(yaw)
        across = -(X - rx) * math.sin(yaw) + (Y - ry) * math.cos(yaw)
        img[disk & (along >= 0.0) & (np.abs(across) <= 0.015)] = (255, 255, 255)
        return np.ascontiguousarray(img)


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
    renderer = Renderer(ROOM)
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
                bag.write("/camera/rgb/image_raw", image_msg(renderer.render(*robot_map_pose(ns)), ns), stamp(ns))
            if ns == EVENT_NS:
                bag.write("/e2map/event", event_msg(ns), stamp(ns))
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
