#!/usr/bin/env python3
"""Builds a small LM-Nav topological graph for the goal_selector's lm_nav rostest and prints
its directory (``<param name="graph" command="..."/>``, so it exists before the node starts).

Four keyframes in the sample room, each seeing mostly one landmark (hashing test encoder,
64-d): node 0 the sofa, 1 the table, 2 the refrigerator, 3 the plant. The directory is the
first argument, default $ROS_HOME/e2map_rostest/room_topo_hashing64 (rebuilt every run).
"""

import os
import sys

import numpy as np
import rospkg

from e2map_llm_bridge.encoders import HashingEncoder
from e2map_llm_bridge.topo_graph import TopoGraphBuilder, TopoGraphSettings

#: (landmark, x, y, yaw) of the keyframes [m, m, rad]
NODES = [
    ("sofa", 1.4, 6.0, 1.57),
    ("table", 3.2, 3.4, 1.57),
    ("refrigerator", 6.8, 6.8, 0.8),
    ("plant", 7.0, 1.0, -0.5),
]


def main():
    out = (
        sys.argv[1]
        if len(sys.argv) > 1
        else os.path.join(rospkg.get_ros_home(), "e2map_rostest", "room_topo_hashing64")
    )
    enc = HashingEncoder(64)
    emb = enc.encode([n[0] for n in NODES] + ["floor"])
    b = TopoGraphBuilder(TopoGraphSettings(spacing=0.5), encoder=enc.name)
    for k, (_word, x, y, yaw) in enumerate(NODES):
        v = 0.7 * emb[k] + 0.3 * emb[-1]
        b.add(float(k), (x, y, yaw), v / np.linalg.norm(v))
    b.graph(meta={"map_frame": "map"}).save(out)
    sys.stdout.write(out)


if __name__ == "__main__":
    main()
