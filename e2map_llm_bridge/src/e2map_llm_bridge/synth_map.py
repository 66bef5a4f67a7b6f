"""A synthetic E2Map of a labelled scene (stand-in for LSeg/CLIP features).

The real E2Map stores a visual-language feature per cell (LSeg in the paper). No such
weights ship offline, so for the sample room we write, for every observed (known) cell,
the *text* embedding of the word naming what is there: the cell's object label from
``labels.pgm`` (objects.yaml's ``label_names``), else "wall" for occupied and "floor"
for free cells, plus small deterministic Gaussian noise (seeded), re-normalised, stored
as float16. Grounding then exercises the same code path as with real features, and
synonyms ("fridge" -> refrigerator) work through the text encoder.
"""

import os

import numpy as np
import yaml

from .e2map_io import OCC_OCCUPIED, OCC_UNKNOWN, E2Map, load_map_server_yaml, read_pgm, save_e2map
from .errors import MapFormatError


def _find_map_yaml(scene_dir):
    # A scene directory may also hold an E2Map (config/maps/room after make build): its
    # occupancy.yaml is the mapped grid, not the scene's drawn one.
    skip = {"objects.yaml", "e2map.yaml", "ground_truth.yaml"}
    if os.path.isfile(os.path.join(scene_dir, "e2map.yaml")):
        skip.add("occupancy.yaml")
    for name in sorted(os.listdir(scene_dir)):
        if name.endswith(".yaml") and name not in skip:
            with open(os.path.join(scene_dir, name)) as f:
                d = yaml.safe_load(f)
            if isinstance(d, dict) and "image" in d and "resolution" in d:
                return os.path.join(scene_dir, name)
    raise MapFormatError("%s: no map_server YAML (with image/resolution) found" % scene_dir)


def build_synthetic_map(scene_dir, encoder, noise=0.1, seed=7):
    """E2Map of a scene directory (map_server YAML + objects.yaml + labels image).

    ``noise`` is the expected norm of the Gaussian noise added to each unit feature.
    """
    objects_yaml = os.path.join(scene_dir, "objects.yaml")
    if not os.path.isfile(objects_yaml):
        raise MapFormatError("%s: missing objects.yaml" % scene_dir)
    with open(objects_yaml) as f:
        objects = yaml.safe_load(f) or {}
    label_names = [str(s) for s in objects.get("label_names") or []]
    grid = load_map_server_yaml(_find_map_yaml(scene_dir))
    labels = np.zeros((grid.height, grid.width), dtype=np.uint16)
    if objects.get("labels_image"):
        img = read_pgm(os.path.join(scene_dir, objects["labels_image"]))
        if img.shape != (grid.height, grid.width):
            raise MapFormatError(
                "%s: labels image %s does not match the map size %dx%d"
                % (scene_dir, img.shape, grid.width, grid.height)
            )
        labels = img[::-1].astype(np.uint16)
        if int(labels.max()) > len(label_names):
            raise MapFormatError("%s: label id %d without a label name" % (scene_dir, int(labels.max())))
    words = ["floor", "wall"] + label_names
    emb = encoder.encode(words).astype(np.float32)
    occ = grid.occupancy
    word_idx = np.where(occ == OCC_OCCUPIED, 1, 0).astype(np.int64)
    word_idx[labels > 0] = labels[labels > 0].astype(np.int64) + 1
    observed = (occ != OCC_UNKNOWN) | (labels > 0)
    cells = np.flatnonzero(observed.ravel()).astype(np.int32)
    feats = emb[word_idx.ravel()[cells]]
    rng = np.random.RandomState(seed)
    feats = feats + rng.normal(0.0, noise / np.sqrt(encoder.dim), size=feats.shape).astype(np.float32)
    feats /= np.linalg.norm(feats, axis=1, keepdims=True)
    return E2Map(
        resolution=grid.resolution,
        width=grid.width,
        height=grid.height,
        occupancy=occ,
        origin=list(grid.origin),
        features=feats.astype(np.float16),
        feature_cells=cells,
        encoder=encoder.name,
        labels=labels,
        label_names=label_names,
    )


def write_synthetic_map(scene_dir, out_dir, encoder, noise=0.1, seed=7):
    """Build and save (atomically) the synthetic map; returns the E2Map."""
    m = build_synthetic_map(scene_dir, encoder, noise, seed)
    save_e2map(m, out_dir)
    return m
