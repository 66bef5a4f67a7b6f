#!/usr/bin/env python3
"""Writes the sample room used by the demo, the tests and the examples:

  config/maps/room/objects.yaml  the scene: walls and objects as axis-aligned boxes [m, map frame]
  config/maps/room/room.pgm/.yaml  its occupancy in map_server format (0.05 m cells)
  config/maps/room/labels.pgm      per-cell object id (0 = none, k = objects[k-1]), same geometry

The layout is ours: an 8 m x 8 m room with the objects the paper's instructions name
(chair, picture, microwave, table, door, sofa, refrigerator, ...). Run it again only
when the layout changes; the files are committed.
"""

import os
import sys

import numpy as np
import yaml

RES = 0.05
SIZE = 8.0  # m
WALL = 0.1  # m

# name, centre x, centre y, size x, size y   (metres, map frame; +x right, +y up)
OBJECTS = [
    ("wall", 4.0, WALL / 2, SIZE, WALL),  # bottom wall (-y)
    ("wall", 4.0, SIZE - WALL / 2, SIZE, WALL),  # top wall (+y)
    ("wall", WALL / 2, 4.0, WALL, SIZE),  # left wall (-x)
    ("wall", SIZE - WALL / 2, 4.0, WALL, SIZE),  # right wall (+x)
    ("wall", 5.5, 4.6, WALL, 2.8),  # inner wall a person can hide behind
    ("door", 6.6, WALL / 2, 0.9, WALL),  # door in the bottom wall
    ("picture", WALL / 2, 3.5, WALL, 0.8),  # picture on the left wall
    ("table", 3.2, 4.2, 1.2, 0.8),
    ("chair", 3.2, 3.2, 0.5, 0.5),  # below (-y) the table
    ("sofa", 1.4, 6.9, 1.8, 0.8),
    ("refrigerator", 7.45, 7.35, 0.7, 0.7),
    ("microwave", 6.4, 7.7, 0.5, 0.4),
    ("tv", 3.6, 7.8, 1.0, 0.2),
    ("plant", 7.5, 0.6, 0.4, 0.4),
    ("cabinet", 0.5, 0.6, 0.6, 0.8),
]


def main(out_dir):
    n = int(round(SIZE / RES))
    occ = np.zeros((n, n), dtype=np.uint8)  # [iy, ix], iy = 0 at the map origin (bottom)
    labels = np.zeros((n, n), dtype=np.uint8)
    names = []
    for name, cx, cy, sx, sy in OBJECTS:
        if name not in names:
            names.append(name)
        x0, x1 = cx - sx / 2, cx + sx / 2
        y0, y1 = cy - sy / 2, cy + sy / 2
        ix0, ix1 = int(np.floor(x0 / RES + 1e-9)), int(np.ceil(x1 / RES - 1e-9))
        iy0, iy1 = int(np.floor(y0 / RES + 1e-9)), int(np.ceil(y1 / RES - 1e-9))
        occ[max(iy0, 0) : min(iy1, n), max(ix0, 0) : min(ix1, n)] = 1
        labels[max(iy0, 0) : min(iy1, n), max(ix0, 0) : min(ix1, n)] = names.index(name) + 1
    os.makedirs(out_dir, exist_ok=True)
    # map_server PGM: first image row is the top of the map (max y); 0 = occupied, 254 = free.
    img = np.where(occ[::-1] > 0, 0, 254).astype(np.uint8)
    with open(os.path.join(out_dir, "room.pgm"), "wb") as fh:
        fh.write(b"P5\n%d %d\n255\n" % (n, n))
        fh.write(img.tobytes())
    with open(os.path.join(out_dir, "labels.pgm"), "wb") as fh:
        fh.write(b"P5\n%d %d\n255\n" % (n, n))
        fh.write(labels[::-1].tobytes())
    with open(os.path.join(out_dir, "room.yaml"), "w") as fh:
        fh.write(
            "image: room.pgm\nresolution: %.3f\norigin: [0.0, 0.0, 0.0]\n"
            "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n" % RES
        )
    scene = {
        "frame_id": "map",
        "resolution": RES,
        "size": [SIZE, SIZE],
        "labels_image": "labels.pgm",
        "label_names": names,
        "objects": [{"name": o[0], "center": [o[1], o[2]], "size": [o[3], o[4]]} for o in OBJECTS],
    }
    with open(os.path.join(out_dir, "objects.yaml"), "w") as fh:
        fh.write("# The sample room (tools/make_room_map.py): axis-aligned boxes, metres, map frame.\n")
        fh.write("# labels.pgm holds label_names index + 1 per cell (0 = none), map_server row order.\n")
        yaml.safe_dump(scene, fh, sort_keys=False)
    print("wrote %s: %dx%d cells, %d occupied" % (out_dir, n, n, int(occ.sum())))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "config", "maps", "room"))
