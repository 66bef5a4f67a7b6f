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
