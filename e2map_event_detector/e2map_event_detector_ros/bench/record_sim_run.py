#!/usr/bin/env python3
"""Records a scripted run of the MuJoCo simulator (ROS-free) for e2map_event_detector_replay.

The robot starts at the scenario's start pose and follows ROUTE (a Python list of ("go", x, y)
and ("spin", turns) steps, e2map_sim.route) on its true pose. Written, one per line: the map
(M resolution width height cells; the E2Map's occupancy.pgm by default), each command
(C t v), odometry at 50 Hz (O t v), contacts with the robot pose (K t x y yaw n x y ...) and
each 10 Hz scan (S t x y yaw n ranges...).
  python3 record_sim_run.py SCENARIO "[('go', 4.5, 6.5), ('go', 6.5, 6.6)]" OUT.txt [MAP.pgm]
  .devel/lib/e2map_event_detector/e2map_event_detector_replay OUT.txt
"""

import ast
import dataclasses
import os
import sys

import numpy as np
import yaml
from e2map_sim import default_world_path, load_world
from e2map_sim.actors import resolve_scenario
from e2map_sim.route import RouteFollower
from e2map_sim.sim import Simulator
from PIL import Image

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", ".."))


def map_line(pgm):
    """The M line of a map_server PGM (thresholds 0.65 / 0.196, origin at 0, 0.05 m cells)."""
    img = np.asarray(Image.open(pgm).convert("L"), dtype=float)[::-1, :]
    p = (255.0 - img) / 255.0
    occ = np.where(p > 0.65, 100, np.where(p < 0.196, 0, -1)).astype(int)
    return "M 0.05 %d %d %s\n" % (occ.shape[1], occ.shape[0], " ".join(map(str, occ.ravel())))


def main():
    scenario, route, out = sys.argv[1], ast.literal_eval(sys.argv[2]), sys.argv[3]
    pgm = sys.argv[4] if len(sys.argv) > 4 else os.path.join(ROOT, "config", "maps", "room", "occupancy.pgm")
    with open(resolve_scenario(scenario)) as fh:
        start = yaml.safe_load(fh).get("start", {})
    world = load_world(default_world_path())
    pose0 = (start.get("x", world.robot.start[0]), start.get("y", world.robot.start[1]), start.get("yaw", 0.0))
    world = dataclasses.replace(world, robot=dataclasses.replace(world.robot, start=pose0))
    sim = Simulator(world, scenario=scenario)
    follower = RouteFollower(route, pose0[:2], world.robot.v_max, world.robot.w_max)
    t = 0.0
    with open(out, "w") as f:
        f.write(map_line(pgm))
        while not follower.done() and t < 120.0:
            v, w = follower.command(sim.pose())
            sim.set_cmd_vel(v, w)
            f.write("C %.3f %.4f\n" % (t, v))
            for _ in range(5):
                sim.step(0.02)
                t += 0.02
                f.write("O %.3f %.5f\n" % (t, sim.odometry()[1][0]))
                c = sim.contacts()
                p = sim.pose()
                pts = " ".join("%.4f %.4f" % (k.point[0], k.point[1]) for k in c)
                f.write("K %.3f %.4f %.4f %.4f %d %s\n" % (t, p.x, p.y, p.yaw, len(c), pts))
            p = sim.pose()
            ranges = " ".join("%.4f" % x if np.isfinite(x) else "inf" for x in sim.scan())
            f.write("S %.3f %.4f %.4f %.4f %d %s\n" % (t, p.x, p.y, p.yaw, len(sim.laser_angles), ranges))
    print("recorded %.1f s to %s, end pose %s" % (t, out, tuple(round(x, 2) for x in sim.pose())))


if __name__ == "__main__":
    main()
