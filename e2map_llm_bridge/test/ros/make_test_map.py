#!/usr/bin/env python3
"""Builds the sample room's synthetic E2Map for the rostests and prints its directory.

Used as `<param name="map" command="..."/>` in the .test files, so the map exists before
the nodes start. The hashing test encoder is used (fast, needs numpy only, exact object
words); the directory is the first argument, default $ROS_HOME/e2map_rostest/room_hashing64
(rebuilt every run). A bare name (no "/") is a directory under $ROS_HOME/e2map_rostest, so
that a test can have a map of its own (one that its nodes change).
"""

import os
import sys

import rospkg

from e2map_llm_bridge.encoders import HashingEncoder
from e2map_llm_bridge.synth_map import write_synthetic_map


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    scene = os.path.normpath(os.path.join(here, "..", "..", "..", "config", "maps", "room"))
    out = sys.argv[1] if len(sys.argv) > 1 else "room_hashing64"
    if os.sep not in out:
        out = os.path.join(rospkg.get_ros_home(), "e2map_rostest", out)
    os.makedirs(os.path.dirname(out), exist_ok=True)
    write_synthetic_map(scene, out, HashingEncoder(64), noise=0.1, seed=7)
    sys.stdout.write(out)


if __name__ == "__main__":
    main()
