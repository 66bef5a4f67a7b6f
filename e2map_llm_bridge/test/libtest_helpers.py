"""Paths and builders of small synthetic feature maps for the library tests."""

import os

import numpy as np

from e2map_llm_bridge.e2map_io import E2Map

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", ".."))
ROOM = os.path.join(REPO, "config", "maps", "room")
SHARED_EXAMPLES = os.path.normpath(os.path.join(REPO, "..", "shared", "examples"))
DATA = os.path.join(HERE, "data")


def examples_file(name):
    """An example file of ../shared/examples (beside the repository), or the copy in
    test/data when the repository is used without shared/ (e.g. in a catkin workspace)."""
    p = os.path.join(SHARED_EXAMPLES, name)
    return p if os.path.isfile(p) else os.path.join(DATA, name)


def feature_map(encoder, size, objects, resolution=0.05, occupied=True, blend=None):
    """A size x size map whose cells all carry the feature of "floor", except the boxes in
    ``objects``: list of (word, ix0, iy0, ix1, iy1) (inclusive). ``blend``: optional
    {object index: (other word, weight)} mixing a second word into that box's features."""
    words = ["floor"] + [o[0] for o in objects]
    extra = [b[0] for b in (blend or {}).values()]
    emb = encoder.encode(words + extra)
    occ = np.zeros((size, size), dtype=np.int8)
    feats = np.tile(emb[0], (size * size, 1)).reshape(size, size, -1)
    for k, (_word, x0, y0, x1, y1) in enumerate(objects):
        f = emb[k + 1]
        if blend and k in blend:
            other, w = blend[k]
            f = f + w * emb[len(words) + extra.index(other)]
            f = f / np.linalg.norm(f)
        feats[y0 : y1 + 1, x0 : x1 + 1] = f
        if occupied:
            occ[y0 : y1 + 1, x0 : x1 + 1] = 100
    cells = np.arange(size * size, dtype=np.int32)
    return E2Map(
        resolution=resolution,
        width=size,
        height=size,
        occupancy=occ,
        features=feats.reshape(size * size, -1).astype(np.float16),
        feature_cells=cells,
        encoder=encoder.name,
    )


#: The sample room's object labels after issue 10 (boxes: label, centre x, y, size x, y [m]) on an
#: 8 m x 8 m map at 0.05 m; the scene tests grounding and the labelled instruction set use them.
LABEL_ROOM = [
    ("door", 6.6, 0.05, 0.9, 0.1),
    ("picture", 0.05, 3.5, 0.1, 0.8),
    ("table", 3.2, 4.2, 1.2, 0.8),
    ("chair", 3.2, 3.2, 0.5, 0.5),
    ("sofa", 1.4, 6.9, 1.8, 0.8),
    ("refrigerator", 7.45, 7.35, 0.7, 0.7),
    ("microwave", 6.4, 7.7, 0.5, 0.4),
    ("counter", 5.6, 7.6, 1.0, 0.6),
    ("tv", 3.6, 7.8, 1.0, 0.2),
    ("shelf", 0.4, 1.5, 0.6, 1.0),
    ("plant", 7.5, 0.6, 0.4, 0.4),
]


def write_label_scene(directory, boxes=LABEL_ROOM, size_m=8.0, resolution=0.05):
    """A labelled scene (room.yaml + room.pgm + labels.pgm + objects.yaml) with walls round the
    border, "wall" and "floor" labels and the given boxes; returns the map_server YAML path."""
    import yaml

    from e2map_llm_bridge.pgm import write_pgm

    n = int(round(size_m / resolution))
    names = ["wall", "floor"] + [b[0] for b in boxes]
    occ = np.full((n, n), 254, dtype=np.uint8)  # free, map_server row order (top row first)
    labels = np.full((n, n), 2, dtype=np.uint8)  # floor
    occ[[0, 1, -2, -1], :] = 0
    occ[:, [0, 1, -2, -1]] = 0
    labels[occ == 0] = 1
    for k, (_name, cx, cy, sx, sy) in enumerate(boxes):
        x0, x1 = int(round((cx - sx / 2) / resolution)), int(round((cx + sx / 2) / resolution))
        y0, y1 = int(round((cy - sy / 2) / resolution)), int(round((cy + sy / 2) / resolution))
        rows = slice(n - max(y1, y0 + 1), n - y0)
        cols = slice(x0, max(x1, x0 + 1))
        occ[rows, cols] = 0
        labels[rows, cols] = k + 3
    os.makedirs(directory, exist_ok=True)
    write_pgm(os.path.join(directory, "room.pgm"), occ)
    write_pgm(os.path.join(directory, "labels.pgm"), labels)
    meta = {"image": "room.pgm", "resolution": resolution, "origin": [0.0, 0.0, 0.0], "negate": 0,
            "occupied_thresh": 0.65, "free_thresh": 0.196}  # fmt: skip
    with open(os.path.join(directory, "room.yaml"), "w") as f:
        yaml.safe_dump(meta, f)
    with open(os.path.join(directory, "objects.yaml"), "w") as f:
        yaml.safe_dump({"labels_image": "labels.pgm", "label_names": names}, f)
    return os.path.join(directory, "room.yaml")
