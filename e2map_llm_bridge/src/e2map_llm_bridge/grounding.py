"""Object grounding on an E2Map's per-cell language features (Kim et al. 2024, Sec. III-B).

For an object word ``q`` the encoder embeds ``q`` and the neutral words (default
"other", "floor", "wall"); every observed cell is labelled with the word of highest
cosine similarity to its feature (argmax). The cells labelled ``q`` are split into
clusters by contour following (``cv2.findContours``, Suzuki & Abe 1985; each external
contour, filled, intersected with the label mask). Clusters smaller than
``min_cluster_cells`` or whose mean similarity to ``q`` is below
``min_mean_similarity`` are rejected, and the remaining one is chosen by
``choose``:

* ``confidence`` (default, as the authors): the highest mean similarity to ``q``
  (ties: the larger cluster);
* ``nearest`` (as VLMaps): the cluster with a cell nearest to a reference point
  (the robot / previous goal), falling back to ``confidence`` without one;
* ``largest``: the most cells.

A map that carries labels (``label_names`` and a label image, e.g. the sample room or a
map whose features are text embeddings of object labels) is grounded in its vocabulary
first: the word is scored against every label of the map with
:func:`label_similarity_matrix` and the best label must reach ``min_similarity`` (the
threshold calibrated on the shipped pair set, see grounding_calibration.py), else the
word is refused with the nearest labels and their scores ("no 'window' in the map;
nearest: door 0.42, wall 0.33"). The clusters are then those of that label's cells, with or
without features (an object e2map_server merged from an event's points has none, or the
features of the floor it was observed as), and ``min_mean_similarity`` does not reject them:
the label is the object, the features only rank its clusters.
Every Cluster reports the label it grounded to and that similarity.
"""

from dataclasses import dataclass
from typing import Tuple

import numpy as np

from .config import GroundingSettings
from .errors import GroundingError

#: how a query word is embedded for label scores (prompt found by the calibration)
QUERY_TEMPLATE = "the {}"
#: how a map label is embedded for label scores
LABEL_TEMPLATE = "a picture of a {}"


def _templated(encoder, template, words):
    v = encoder.encode([template.format(" ".join(str(w).split())) for w in words]).astype(np.float64)
    return v / np.maximum(np.linalg.norm(v, axis=1, keepdims=True), 1e-12)


def label_similarity_matrix(encoder, words, labels, label_vectors=None):
    """Cosine similarity ``[len(words), len(labels)]`` of the templated embeddings
    (``label_vectors``: the labels' templated embeddings, if already computed)."""
    lab = label_vectors if label_vectors is not None else _templated(encoder, LABEL_TEMPLATE, labels)
    return _templated(encoder, QUERY_TEMPLATE, words) @ lab.T


def format_nearest(nearest, count=3):
    """``"door 0.42, wall 0.33"`` of a [(label, similarity)] list."""
    return ", ".join("%s %.2f" % (lab, sim) for lab, sim in nearest[:count])


@dataclass
class Cluster:
    """A grounded object: one cluster of cells."""

    word: str  #: the object word as asked
    cells: np.ndarray  #: int64 linear cell indices (iy * width + ix), ascending
    centroid: Tuple[float, float]  #: mean of the cells' centres, map frame [m]
    mean_similarity: float  #: mean cosine similarity of the cells' features to the word
    clusters_found: int = 0  #: clusters of this word before rejection
    clusters_kept: int = 0  #: clusters that passed the size / similarity thresholds
    label: str = ""  #: the map label it grounded to ("" on a map without labels)
    similarity: float = 0.0  #: score of the word against that label (else the mean similarity)

    @property
    def size(self):
        return int(self.cells.size)

    def to_dict(self, resolution=None):
        d = {
            "word": self.word,
            "centroid": [round(float(self.centroid[0]), 4), round(float(self.centroid[1]), 4)],
            "size": self.size,
            "mean_similarity": round(float(self.mean_similarity), 4),
            "clusters_found": self.clusters_found,
            "clusters_kept": self.clusters_kept,
            "label": self.label,
            "similarity": round(float(self.similarity), 4),
        }
        if resolution:
            d["area_m2"] = round(self.size * resolution * resolution, 4)
        return d


class LabelVocabulary(object):
    """A list of map labels with their label scores: ``nearest_labels(word)``, ``match(word)``
    (the matcher of the offline parser; Grounder offers the same interface)."""

    def __init__(self, encoder, labels, threshold=None):
        from .defaults import GROUNDING_MIN_SIMILARITY

        self.encoder = encoder
        self.vocabulary = list(labels)
        self.threshold = GROUNDING_MIN_SIMILARITY if threshold is None else float(threshold)
        self._cache = {}
        self._label_vectors = None

    def nearest_labels(self, word):
        """``[(label, similarity)]`` best first."""
        word = " ".join(str(word).split())
        if word not in self._cache:
            if self._label_vectors is None:
                self._label_vectors = _templated(self.encoder, LABEL_TEMPLATE, self.vocabulary)
            sims = label_similarity_matrix(self.encoder, [word], self.vocabulary, self._label_vectors)[0]
            # the label itself always matches (whatever the encoder makes of the prompts)
            sims = np.where([lab.lower() == word.lower() for lab in self.vocabulary], 1.0, sims)
            order = sorted(range(len(self.vocabulary)), key=lambda k: (-sims[k], self.vocabulary[k]))
            self._cache[word] = [(self.vocabulary[k], float(sims[k])) for k in order]
        return self._cache[word]

    def match(self, word):
        """``(label, similarity)`` or GroundingError naming the nearest labels."""
        nearest = self.nearest_labels(word)
        if not nearest or nearest[0][1] < self.threshold:
            raise GroundingError(
                "no %r in the map; nearest: %s (below grounding.min_similarity %.4f)"
                % (" ".join(str(word).split())[:64], format_nearest(nearest), self.threshold)
            )
        return nearest[0]


class Grounder(object):
    """``Grounder(e2map, encoder, settings).ground(word, near_xy=None) -> Cluster``."""

    def __init__(self, e2map, encoder, settings=None):
        if e2map.features is None or e2map.feature_cells is None or e2map.feature_dim == 0:
            raise GroundingError("the map has no language features (feature_dim 0): cannot ground objects")
        if encoder.dim != e2map.feature_dim:
            raise GroundingError(
                "encoder %s gives %d-d vectors but the map's features are %d-d (encoder %r)"
                % (encoder.name, encoder.dim, e2map.feature_dim, e2map.encoder)
            )
        self.map = e2map
        self.encoder = encoder
        self.settings = settings if settings is not None else GroundingSettings()
        self.settings.validate()
        self._cells = np.asarray(e2map.feature_cells).astype(np.int64)
        if self.settings.use_obstacles_only:
            occ = e2map.occupied_mask().ravel()
            self._keep = occ[self._cells]
        else:
            self._keep = np.ones(self._cells.size, dtype=bool)
        self.labels = LabelVocabulary(encoder, map_vocabulary(e2map), self.settings.min_similarity)

    @property
    def vocabulary(self):
        """The map's labels ([] on a map without labels)."""
        return self.labels.vocabulary

    @property
    def threshold(self):
        """grounding.min_similarity."""
        return self.labels.threshold

    def nearest_labels(self, word):
        """``[(label, similarity)]`` of the map's labels, best first ([] without labels)."""
        return self.labels.nearest_labels(word) if self.vocabulary else []

    def _label_mask(self, label):
        """bool [H*W]: cells whose label is ``label``."""
        m = self.map
        ids = [k + 1 for k, name in enumerate(m.label_names) if name == label]
        return np.isin(np.asarray(m.labels).ravel(), ids)

    #: normalised float32 features are kept in memory up to this size [bytes]; larger maps
    #: are converted chunk by chunk on every query (memory-mapped features stay on disk)
    cache_limit_bytes = 256 * 1024 * 1024

    def _normalised(self, s, e):
        f = np.asarray(self.map.features[s:e], dtype=np.float32)
        n = np.linalg.norm(f, axis=1, keepdims=True)
        n[n == 0] = 1.0
        return f / n

    def similarities(self, words, chunk=65536):
        """Cosine similarity ``[M, len(words)]`` of every observed cell's feature to each word."""
        emb = self.encoder.encode(list(words)).astype(np.float32)
        feats = self.map.features
        m = feats.shape[0]
        if getattr(self, "_cache", None) is None and m * feats.shape[1] * 4 <= self.cache_limit_bytes:
            self._cache = self._normalised(0, m)
        if getattr(self, "_cache", None) is not None:
            return self._cache @ emb.T
        out = np.empty((m, emb.shape[0]), dtype=np.float32)
        for s in range(0, m, chunk):
            out[s : s + chunk] = self._normalised(s, s + chunk) @ emb.T
        return out

    def clusters(self, word, label=None, label_similarity=0.0):
        """All clusters of ``word`` (before rejection): list of (cells, mean_similarity).
        With ``label`` (a map label), the cells are those of the label, not the argmax, also
        cells without a feature (an object e2map_server merged from an event's points); the
        mean similarity is then over the cluster's cells with features, or
        ``label_similarity`` if it has none."""
        import cv2

        word = " ".join(str(word).split())
        if not word:
            raise GroundingError("empty object word")
        neutral = [w for w in self.settings.neutral_words if w.lower() != word.lower()]
        sims = self.similarities([word] + neutral)
        m = self.map
        grid = np.zeros(m.width * m.height, dtype=np.uint8)
        if label is None:
            hit = (np.argmax(sims, axis=1) == 0) & self._keep
            grid[self._cells[hit]] = 1
        else:
            mask = self._label_mask(label)
            if self.settings.use_obstacles_only:
                mask &= m.occupied_mask().ravel()
            grid[mask] = 1
        grid = grid.reshape(m.height, m.width)
        sim_grid = np.zeros(m.width * m.height, dtype=np.float32)
        sim_grid[self._cells] = sims[:, 0]
        featured = np.zeros(m.width * m.height, dtype=bool)
        featured[self._cells] = True
        contours, _ = cv2.findContours(grid, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
        out = []
        for c in contours:
            filled = np.zeros_like(grid)
            cv2.drawContours(filled, [c], -1, 1, thickness=cv2.FILLED)
            cells = np.flatnonzero((filled & grid).ravel())
            if cells.size == 0:
                continue
            with_feature = cells[featured[cells]]
            if with_feature.size:
                out.append((cells, float(sim_grid[with_feature].mean())))
            else:
                out.append((cells, float(label_similarity)))
        return out

    def match_label(self, word):
        """``(label, similarity)`` the word grounds to on a labelled map (None, 0.0 on a map
        without labels); GroundingError naming the nearest labels below ``min_similarity``."""
        if not self.vocabulary:
            return None, 0.0
        return self.labels.match(word)

    def ground(self, word, near_xy=None):
        """The chosen cluster of ``word``; GroundingError naming why if none passes."""
        s = self.settings
        label, label_sim = self.match_label(word)
        found = self.clusters(word, label, label_sim)
        # a label's cells are the object (its score passed min_similarity): features only rank them
        floor = s.min_mean_similarity if label is None else -np.inf
        kept = [(c, ms) for c, ms in found if c.size >= s.min_cluster_cells and ms >= floor]
        if not kept:
            if not found:
                raise GroundingError(
                    "object %r not found on the map (no cell is closer to it than to %s)"
                    % (word, "/".join(s.neutral_words))
                )
            best = max(found, key=lambda t: (t[1], t[0].size))
            raise GroundingError(
                "object %r: %d cluster(s) found but all rejected (best: %d cells, mean similarity "
                "%.3f; need >= %d cells and >= %.3f)"
                % (word, len(found), best[0].size, best[1], s.min_cluster_cells, s.min_mean_similarity)
            )
        m = self.map
        if s.choose == "nearest" and near_xy is not None:

            def dist(t):
                ix, iy = t[0] % m.width, t[0] // m.width
                x, y = m.cell_center(ix, iy)
                return float(np.min((x - near_xy[0]) ** 2 + (y - near_xy[1]) ** 2))

            cells, ms = min(kept, key=dist)
        elif s.choose == "largest":
            cells, ms = max(kept, key=lambda t: (t[0].size, t[1]))
        else:
            cells, ms = max(kept, key=lambda t: (t[1], t[0].size))
        ix, iy = cells % m.width, cells // m.width
        x, y = m.cell_center(ix, iy)
        return Cluster(
            word=" ".join(str(word).split()),
            cells=cells.astype(np.int64),
            centroid=(float(np.mean(x)), float(np.mean(y))),
            mean_similarity=ms,
            clusters_found=len(found),
            clusters_kept=len(kept),
            label=label or "",
            similarity=label_sim if label else ms,
        )


def map_vocabulary(e2map):
    """The distinct label names that label at least one cell of the map, in label order."""
    names = list(getattr(e2map, "label_names", None) or [])
    labels = getattr(e2map, "labels", None)
    if not names or labels is None:
        return []
    present = set(int(v) for v in np.unique(np.asarray(labels)) if v > 0)
    out = []
    for k, name in enumerate(names):
        if k + 1 in present and name not in out:
            out.append(name)
    return out
