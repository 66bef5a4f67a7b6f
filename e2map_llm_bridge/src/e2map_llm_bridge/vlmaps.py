"""VLMaps baseline: a binary obstacle map made by grounding a list of obstacle words.

VLMaps (Huang et al. 2023) plans on an obstacle map that it reads off its own language
features: every cell is labelled with the word of highest cosine similarity among the
obstacle words and the free words, and the cells labelled with an obstacle word are
obstacles. This module does the same on an E2Map's per-cell features (the argmax of
grounding.Grounder.clusters, over all obstacle words at once):

* ``words`` (default :data:`DEFAULT_OBSTACLE_WORDS`): the obstacle categories as a VLMaps
  user writes them for an indoor room (the sample room's furniture, walls and door);
* ``free_words`` (default ``floor``, ``other``): the competing non-obstacle words; a cell
  whose best word is one of them is free. ``floor`` is needed: VLMaps' category list has it,
  and without it floor features would go to the nearest obstacle word;
* ``min_similarity``: a cell whose best obstacle word scores below this cosine stays free;
* ``unobserved`` (default ``unknown``): VLMaps knows only what its features say, so a cell
  without a feature (never seen, or the filled inside of a wall or piece of furniture) is
  neither obstacle nor free: it is written as unknown, and the costmap's own unknown policy
  applies (``free`` writes such cells as free instead).

The result is written in map_server format (``obstacles.yaml`` + ``obstacles.pgm``, the
E2Map's resolution and origin) with ``obstacles.json`` (words, cell counts, agreement with
the E2Map's occupancy). Settings come from config/baselines.yaml (section ``obstacle_map``)
or the CLI flags; see e2map_llm_bridge/README.md ("Baselines").
"""

import json
import os
from dataclasses import dataclass, field, fields
from typing import List

import numpy as np
import yaml

from .atomic import atomic_write_bytes
from .e2map_io import OCC_FREE, OCC_OCCUPIED, OCC_UNKNOWN, PGM_FREE, PGM_OCCUPIED, PGM_UNKNOWN
from .errors import ConfigError, GroundingError
from .pgm import write_pgm

#: VLMaps' obstacle categories for an indoor room (the sample room's classes, as a user writes them)
DEFAULT_OBSTACLE_WORDS = (
    "wall",
    "door",
    "table",
    "chair",
    "sofa",
    "refrigerator",
    "counter",
    "shelf",
    "tv",
    "plant",
    "microwave",
    "picture",
)
#: the non-obstacle words competing in the argmax
DEFAULT_FREE_WORDS = ("floor", "other")
#: what a cell without a feature becomes
UNOBSERVED_CHOICES = ("unknown", "free")


@dataclass
class ObstacleMapSettings:
    """Settings of the VLMaps obstacle map (config/baselines.yaml, section ``obstacle_map``)."""

    words: List[str] = field(default_factory=lambda: list(DEFAULT_OBSTACLE_WORDS))  #: obstacle words
    free_words: List[str] = field(default_factory=lambda: list(DEFAULT_FREE_WORDS))  #: non-obstacle words
    min_similarity: float = 0.0  #: [cosine] an obstacle word scoring lower at a cell leaves it free
    unobserved: str = "unknown"  #: cells without a feature: unknown | free

    def validate(self):
        """ConfigError naming the bad setting."""
        for name in ("words", "free_words"):
            v = getattr(self, name)
            if not isinstance(v, (list, tuple)) or not all(isinstance(w, str) and w.strip() for w in v):
                raise ConfigError("obstacle_map.%s must be a list of non-empty words, got %r" % (name, v))
        if not self.words:
            raise ConfigError("obstacle_map.words is empty: name at least one obstacle word")
        clash = sorted(set(_norm(w) for w in self.words) & set(_norm(w) for w in self.free_words))
        if clash:
            raise ConfigError("obstacle_map: %s both an obstacle and a free word" % ", ".join(clash))
        s = self.min_similarity
        if isinstance(s, bool) or not isinstance(s, (int, float)) or not -1.0 <= s <= 1.0:
            raise ConfigError("obstacle_map.min_similarity must lie in [-1, 1], got %r" % (s,))
        if self.unobserved not in UNOBSERVED_CHOICES:
            raise ConfigError("obstacle_map.unobserved must be unknown or free, got %r" % (self.unobserved,))
        return self


def _norm(word):
    return " ".join(str(word).split()).lower()


def parse_words(text):
    """``"wall, table,chair"`` -> ``["wall", "table", "chair"]`` (ConfigError if none)."""
    words = [w.strip() for w in str(text).split(",") if w.strip()]
    if not words:
        raise ConfigError("--words is empty: name at least one obstacle word (comma-separated)")
    return words


def load_section(path, section, cls):
    """``cls`` filled from ``section`` of a YAML file ("" = defaults); unknown keys are an error."""
    data = {}
    if path:
        if not os.path.isfile(path):
            raise ConfigError("baselines settings file not found: %s" % path)
        with open(path) as fh:
            try:
                data = yaml.safe_load(fh) or {}
            except yaml.YAMLError as exc:
                raise ConfigError("%s: not valid YAML: %s" % (path, exc))
        if not isinstance(data, dict):
            raise ConfigError("%s: expected a mapping of sections" % path)
        data = data.get(section) or {}
        if not isinstance(data, dict):
            raise ConfigError("%s: section %s must be a mapping" % (path, section))
    known = [f.name for f in fields(cls)]
    unknown = sorted(set(data) - set(known))
    if unknown:
        raise ConfigError("unknown %s settings: %s (known: %s)" % (section, ", ".join(unknown), ", ".join(known)))
    return cls(**data)


def obstacle_grid(e2map, encoder, settings=None):
    """int8 [height, width] occupancy (0 free, 100 obstacle, -1 unknown) of the VLMaps obstacle
    map, and the number of observed cells that each word won ({word: cells})."""
    s = (settings or ObstacleMapSettings()).validate()
    if e2map.features is None or e2map.feature_cells is None or e2map.feature_dim == 0:
        raise GroundingError("the map has no language features (feature_dim 0): no obstacle map")
    if encoder.dim != e2map.feature_dim:
        raise GroundingError(
            "encoder %s gives %d-d vectors but the map's features are %d-d"
            % (encoder.name, encoder.dim, e2map.feature_dim)
        )
    words = list(s.words) + list(s.free_words)
    emb = np.asarray(encoder.encode(words), dtype=np.float32)
    emb /= np.maximum(np.linalg.norm(emb, axis=1, keepdims=True), 1e-12)
    cells = np.asarray(e2map.feature_cells, dtype=np.int64)
    best = np.empty(cells.size, dtype=np.int64)
    score = np.empty(cells.size, dtype=np.float32)
    for a in range(0, cells.size, 65536):
        f = np.asarray(e2map.features[a : a + 65536], dtype=np.float32)
        f /= np.maximum(np.linalg.norm(f, axis=1, keepdims=True), 1e-12)
        sims = f @ emb.T
        best[a : a + 65536] = np.argmax(sims, axis=1)
        score[a : a + 65536] = np.max(sims, axis=1)
    obstacle = (best < len(s.words)) & (score >= s.min_similarity)
    fill = OCC_UNKNOWN if s.unobserved == "unknown" else OCC_FREE
    grid = np.full(e2map.width * e2map.height, fill, dtype=np.int8)
    grid[cells] = OCC_FREE
    grid[cells[obstacle]] = OCC_OCCUPIED
    counts = {w: int(np.sum(best == k)) for k, w in enumerate(words)}
    return grid.reshape(e2map.height, e2map.width), counts


def agreement(grid, e2map):
    """IoU of the obstacle cells with the E2Map's occupied cells: over the whole map and over
    the cells with a feature (what VLMaps can know), plus the cell counts."""
    obs = grid == OCC_OCCUPIED
    occ = e2map.occupied_mask()
    seen = e2map.observed_mask()

    def iou(a, b):
        union = int(np.sum(a | b))
        return float(np.sum(a & b)) / union if union else 1.0

    return {
        "iou": round(iou(obs, occ), 4),
        "iou_observed": round(iou(obs & seen, occ & seen), 4),
        "obstacle_cells": int(obs.sum()),
        "occupied_cells": int(occ.sum()),
        "occupied_without_feature": int(np.sum(occ & ~seen)),
    }


def write_obstacle_map(grid, e2map, directory, report=None):
    """Write ``obstacles.pgm`` + ``obstacles.yaml`` (map_server format, the E2Map's resolution
    and origin) and ``obstacles.json`` (``report``) into ``directory``; returns the YAML path."""
    os.makedirs(directory, exist_ok=True)
    pgm = np.full(grid.shape, PGM_UNKNOWN, dtype=np.uint8)
    pgm[grid == OCC_FREE] = PGM_FREE
    pgm[grid == OCC_OCCUPIED] = PGM_OCCUPIED
    write_pgm(os.path.join(directory, "obstacles.pgm"), pgm[::-1])  # top row first
    meta = {
        "image": "obstacles.pgm",
        "resolution": float(e2map.resolution),
        "origin": [float(v) for v in e2map.origin],
        "negate": 0,
        "occupied_thresh": 0.65,
        "free_thresh": 0.196,
    }
    path = os.path.join(directory, "obstacles.yaml")
    if report is not None:
        payload = json.dumps(report, indent=1, sort_keys=False) + "\n"
        atomic_write_bytes(os.path.join(directory, "obstacles.json"), payload.encode("utf-8"))
    atomic_write_bytes(path, yaml.safe_dump(meta, default_flow_style=None, sort_keys=False).encode("utf-8"))
    return path


def build_obstacle_map(e2map, encoder, directory, settings=None):
    """The whole step: grid, agreement, files. Returns the report dict (also obstacles.json)."""
    s = (settings or ObstacleMapSettings()).validate()
    grid, counts = obstacle_grid(e2map, encoder, s)
    report = {
        "map": e2map.path,
        "out": os.path.join(directory, "obstacles.yaml"),
        "words": list(s.words),
        "free_words": list(s.free_words),
        "min_similarity": float(s.min_similarity),
        "unobserved": s.unobserved,
        "cells_per_word": counts,
    }
    report.update(agreement(grid, e2map))
    write_obstacle_map(grid, e2map, directory, report)
    return report
