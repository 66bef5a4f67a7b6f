#!/usr/bin/env python3
"""Benchmark of the MuJoCo simulator (e2map_sim) on one core.

Usage: python3 test/bench/bench_sim.py OUT.json
Drives the room's mapping route with the camera (RGB + depth + segmentation, 160x120) at
5 Hz and the laser (360 rays, one mj_multiRay) at 10 Hz of sim time, as the ROS node and
the bag recorder do, and writes:
  sim_realtime_factor          simulated seconds per wall second (sensors included)
  sim_physics_realtime_factor  the same without sensors (physics and control only)
  sim_render_ms                one camera instant (three render passes)
  sim_scan_ms                  one laser scan
"""

import json
import os
import sys
import time

# one core: llvmpipe (Mesa's CPU renderer behind EGL) would otherwise start a thread per core
os.environ.setdefault("LP_NUM_THREADS", "1")
os.environ.setdefault("MUJOCO_GL", "egl")
if hasattr(os, "sched_setaffinity"):
    os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "src"))

from e2map_sim import default_world_path, load_world  # noqa: E402
from e2map_sim.route import ROOM_MAPPING_ROUTE, RouteFollower  # noqa: E402
from e2map_sim.sim import Simulator  # noqa: E402

TICK = 0.01  # s of sim time per control tick (the node's default clock period)


def run(sim, sensors, duration):
    """Wall seconds to simulate duration [s] of the mapping route."""
    sim.reset()
    r = sim.world.robot
    follower = RouteFollower(ROOM_MAPPING_ROUTE, r.start[:2], r.v_max, r.w_max)
    t0 = time.perf_counter()
    for tick in range(1, int(round(duration / TICK)) + 1):
        if tick % 5 == 0:
            sim.set_cmd_vel(*follower.command(tuple(sim.pose())))
        sim.step(TICK)
        if sensors and tick % 10 == 0:
            sim.scan()
        if sensors and tick % 20 == 0:
            sim.render()
    return time.perf_counter() - t0


def main(out_path):
    sim = Simulator(load_world(default_world_path()))
    sim.render()  # GL context and buffers outside the timing
    duration = 60.0
    wall = min(run(sim, True, duration) for _ in range(2))
    physics = run(sim, False, duration)
    t = time.perf_counter()
    for _ in range(50):
        sim.render()
    render_ms = (time.perf_counter() - t) / 50 * 1000.0
    t = time.perf_counter()
    for _ in range(200):
        sim.scan()
    scan_ms = (time.perf_counter() - t) / 200 * 1000.0
    sim.close()
    fig = {
        "sim_realtime_factor": round(duration / wall, 1),
        "sim_physics_realtime_factor": round(duration / physics, 1),
        "sim_render_ms": round(render_ms, 2),
        "sim_scan_ms": round(scan_ms, 3),
    }
    with open(out_path, "w") as fh:
        json.dump(fig, fh, indent=2, sort_keys=True)
    for k, v in sorted(fig.items()):
        print("  %-30s %s" % (k, v))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: bench_sim.py OUT.json")
    main(sys.argv[1])
