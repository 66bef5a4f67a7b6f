#!/usr/bin/env python3
"""Measurements behind the event detector's defaults, in the MuJoCo simulator without ROS.

Runs e2map_sim.Simulator (config/worlds/room.yaml, scenario danger_sign) and reports, as JSON:
  laser_range_std_m: per-beam range std over 50 scans of a robot standing still (sensor noise);
  residual_*: distance [m] of scan returns to the nearest occupied cell of a map (p50, p99,
    p99.9, max) over the room's mapping route, returns on the danger sign left out, for the
    world raster (config/maps/room/room.yaml) and the map builder's E2Map (occupancy.yaml);
  sign_beams_at_*: returns on the sign's post at laser height per range;
  start_sign_clearance_m: footprint edge to the sign post at the scenario's start pose;
  drive_speed_mismatch_max_m_s: largest |expected - measured| speed while following the
    mapping route (expected: the command through the 1 m/s^2 acceleration limit);
  blocked_*: pressing into a wall at 0.3 m/s: time from the first contact until the measured
    speed is below 0.15 m/s, and the laser's clearance ahead in contact.
Usage: python3 measure_sim_scans.py [--route-steps N]   (source $(make -s env) first)
"""

import argparse
import json
import math
import os

import numpy as np
from e2map_sim import default_world_path, load_world
from e2map_sim.route import ROOM_MAPPING_ROUTE, RouteFollower
from e2map_sim.sim import Simulator
from PIL import Image
from scipy import ndimage

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", ".."))
SIGN = (0.45, 2.15)
POST_RADIUS = 0.02


def load_grid(yaml_name):
    """(occupied bool [iy, ix] from the origin, resolution) of a map_server map of the room."""
    import yaml

    path = os.path.join(ROOT, "config", "maps", "room", yaml_name)
    with open(path) as fh:
        meta = yaml.safe_load(fh)
    img = np.asarray(Image.open(os.path.join(os.path.dirname(path), meta["image"])).convert("L"), dtype=float)
    occ = (255.0 - img) / 255.0 > meta["occupied_thresh"]
    return occ[::-1, :], float(meta["resolution"])


def residuals(points, occ, res):
    """Distance of each point to the square of its cell's nearest occupied cell."""
    _, idx = ndimage.distance_transform_edt(~occ, return_indices=True)
    out = []
    for x, y in points:
        ix, iy = int(x / res), int(y / res)
        if not (0 <= ix < occ.shape[1] and 0 <= iy < occ.shape[0]):
            continue
        oy, ox = idx[0][iy, ix], idx[1][iy, ix]
        dx = max(ox * res - x, 0.0, x - (ox + 1) * res)
        dy = max(oy * res - y, 0.0, y - (oy + 1) * res)
        out.append(math.hypot(dx, dy))
    return np.asarray(out)


def scan_points(sim):
    pose = sim.pose()
    r = sim.scan()
    a = sim.laser_angles + pose.yaw
    ok = np.isfinite(r)
    return np.stack([pose.x + r[ok] * np.cos(a[ok]), pose.y + r[ok] * np.sin(a[ok])], axis=1)


def motion_figures(world, out):
    """Expected vs measured speed while driving, and when pressing into the right wall."""
    sim = Simulator(world)
    follower = RouteFollower(ROOM_MAPPING_ROUTE[:6], tuple(world.robot.start[:2]), world.robot.v_max, world.robot.w_max)
    expected, worst, t = 0.0, 0.0, 0.0
    while not follower.done() and t < 200.0:
        v, w = follower.command(sim.pose())
        sim.set_cmd_vel(v, w)
        for _ in range(5):
            sim.step(0.02)
            t += 0.02
            expected += max(-0.02, min(0.02, v - expected))
            worst = max(worst, abs(expected - sim.odometry()[1][0]))
    out["drive_speed_mismatch_max_m_s"] = round(worst, 4)
    sim.set_pose(7.5, 4.0, 0.0)
    contact_t, slow_t, clearance = None, None, None
    for k in range(150):
        sim.set_cmd_vel(0.3, 0.0)
        sim.step(0.02)
        if contact_t is None and sim.contacts():
            contact_t = k * 0.02
        if contact_t is not None and slow_t is None and sim.odometry()[1][0] < 0.15:
            slow_t = k * 0.02
        clearance = float(np.min(sim.scan()[175:186])) - world.robot.radius
    out["blocked_slow_after_contact_s"] = round(slow_t - contact_t, 3)
    out["blocked_clearance_ahead_m"] = round(clearance, 4)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--route-steps", type=int, default=len(ROOM_MAPPING_ROUTE))
    args = ap.parse_args()
    world = load_world(default_world_path())
    sim = Simulator(world, scenario="danger_sign")
    out = {}
    scans = np.stack([sim.scan() for _ in range(50) if sim.step(0.1) is None])
    finite = np.isfinite(scans).all(axis=0)
    out["laser_range_std_m"] = float(scans[:, finite].std(axis=0).max())
    p = sim.pose()
    out["start_sign_clearance_m"] = round(
        math.hypot(p.x - SIGN[0], p.y - SIGN[1]) - POST_RADIUS - world.robot.radius, 3
    )
    follower = RouteFollower(ROOM_MAPPING_ROUTE[: args.route_steps], (p.x, p.y), world.robot.v_max, world.robot.w_max)
    pts = []
    t = 0.0
    while not follower.done() and t < 400.0:
        sim.set_cmd_vel(*follower.command(sim.pose()))
        sim.step(0.1)
        t += 0.1
        q = scan_points(sim)
        pts.append(q[np.hypot(q[:, 0] - SIGN[0], q[:, 1] - SIGN[1]) > 0.1])
    pts = np.concatenate(pts)
    out["residual_points"] = int(len(pts))
    for name, yaml_name in (("world_raster", "room.yaml"), ("e2map", "occupancy.yaml")):
        occ, res = load_grid(yaml_name)
        d = residuals(pts, occ, res)
        for q, tag in ((50, "p50"), (99, "p99"), (99.9, "p99_9"), (100, "max")):
            out["residual_%s_%s_m" % (name, tag)] = round(float(np.percentile(d, q)), 4)
        out["residual_%s_over_0_12_fraction" % name] = round(float((d > 0.12).mean()), 5)
    for rng in (0.5, 1.0, 2.0, 3.0):
        sim.set_pose(SIGN[0] + rng + POST_RADIUS, SIGN[1], math.pi)
        q = scan_points(sim)
        out["sign_beams_at_%.1f_m" % rng] = int((np.hypot(q[:, 0] - SIGN[0], q[:, 1] - SIGN[1]) < 0.05).sum())
    motion_figures(world, out)
    print(json.dumps(out, indent=1, sort_keys=True))


if __name__ == "__main__":
    main()
