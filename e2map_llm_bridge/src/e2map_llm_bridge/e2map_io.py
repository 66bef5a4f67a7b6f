"""Read and write the E2Map directory format with numpy (reads versions 1 and 2, writes 1).

The format is the fixed contract of ``e2map_core/e2map_core/doc/e2map_format.md``: a header
``e2map.yaml``, a map_server occupancy image, and ``.npy`` arrays (features of the
observed cells, emotion Gaussians of the occupied cells, optional labels). This module
is the Python twin of e2map_core's C++ reader/writer.

Arrays in memory use the map frame's ``[iy, ix]`` order (row 0 = the row at the
origin, i.e. the bottom of the map), like nav_msgs/OccupancyGrid; the PGM file is
flipped (its first row is the top) as map_server expects.

Saving is atomic per file (``<name>.tmp``, fsync, rename), header last. Loading checks
every array against the header and raises :class:`MapFormatError` naming the file.

A version-2 map (written by e2map_core, e.g. by e2map_server) is a generation: its header
lists the files with sizes and CRC-32 and ends with its own checksum line; the map read is
that snapshot with the generation's experience journal replayed (``journal.py``), exactly
as e2map_core loads it. Writing a map here writes version 1 (plain names, no journal).
"""

import math
import os
from dataclasses import dataclass, field
from typing import Dict, List, Optional

import numpy as np
import yaml

from .atomic import atomic_write, atomic_write_bytes, fsync_dir
from .defaults import DEFAULT_EMOTION, SIGMA0, THRESHOLD
from .errors import MapFormatError
from .journal import PLAIN_NAMES as _PLAIN
from .journal import check_generation as _check_generation
from .journal import replay_journal as _replay_journal
from .pgm import parse_pgm_header, read_pgm, write_pgm

__all__ = [
    "DEFAULT_EMOTION",
    "E2Map",
    "OCC_FREE",
    "OCC_OCCUPIED",
    "OCC_UNKNOWN",
    "PGM_FREE",
    "PGM_OCCUPIED",
    "PGM_UNKNOWN",
    "atomic_write_bytes",
    "initial_emotion",
    "load_e2map",
    "load_map_server_yaml",
    "parse_pgm_header",
    "read_pgm",
    "save_e2map",
    "write_pgm",
]

#: Occupancy values in memory (nav_msgs/OccupancyGrid convention).
OCC_FREE, OCC_OCCUPIED, OCC_UNKNOWN = 0, 100, -1
#: PGM pixel values written for each class.
PGM_OCCUPIED, PGM_FREE, PGM_UNKNOWN = 0, 254, 205

# Emotion values come from the map's own e2map.yaml (section emotion); DEFAULT_EMOTION
# (defaults.py, mirroring e2map_core's EmotionConfig) fills only keys a map does not give.


@dataclass
class E2Map:
    """An E2Map in memory. ``occupancy`` is int8 ``[height, width]`` (0 free, 100 occupied,
    -1 unknown); ``features`` float16 ``[M, C]`` for the sorted linear cells ``feature_cells``;
    ``emotion`` float32 ``[N, 3]`` (sigma_x [m], sigma_y [m], w) for ``emotion_cells``."""

    resolution: float
    width: int
    height: int
    occupancy: np.ndarray
    origin: List[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    frame_id: str = "map"
    features: Optional[np.ndarray] = None
    feature_cells: Optional[np.ndarray] = None
    encoder: str = ""
    emotion: Optional[np.ndarray] = None
    emotion_cells: Optional[np.ndarray] = None
    labels: Optional[np.ndarray] = None
    label_names: List[str] = field(default_factory=list)
    emotion_params: Dict[str, object] = field(default_factory=lambda: dict(DEFAULT_EMOTION))
    path: str = ""
    #: version-2 maps: generation of the snapshot, events in the map (snapshot + journal),
    #: records replayed from the journal, and the warning of a dropped torn last record
    generation: int = 0
    events: int = 0
    journal_records: int = 0
    journal_warning: str = ""

    # ---- geometry -------------------------------------------------------------------
    @property
    def feature_dim(self):
        return 0 if self.features is None else int(self.features.shape[1])

    def cell_center(self, ix, iy):
        """Map-frame (x, y) [m] of the centre of cell (ix, iy) (arrays accepted)."""
        return (
            self.origin[0] + (np.asarray(ix) + 0.5) * self.resolution,
            self.origin[1] + (np.asarray(iy) + 0.5) * self.resolution,
        )

    def world_to_cell(self, x, y):
        """Cell (ix, iy) containing map-frame point (x, y) [m] (may be outside the grid)."""
        return (
            int(math.floor((x - self.origin[0]) / self.resolution)),
            int(math.floor((y - self.origin[1]) / self.resolution)),
        )

    def in_bounds(self, ix, iy):
        return 0 <= ix < self.width and 0 <= iy < self.height

    def occupied_mask(self):
        return self.occupancy == OCC_OCCUPIED

    def free_mask(self, unknown_is_free=False):
        if unknown_is_free:
            return self.occupancy != OCC_OCCUPIED
        return self.occupancy == OCC_FREE

    def observed_mask(self):
        """Cells that have a feature row."""
        m = np.zeros(self.width * self.height, dtype=bool)
        if self.feature_cells is not None:
            m[np.asarray(self.feature_cells)] = True
        return m.reshape(self.height, self.width)


# ---- map_server YAML (the image is read by pgm.py) ---------------------------------------


def load_map_server_yaml(path):
    """A map_server YAML + image as an E2Map without features (map_server thresholds:
    p = (255 - v) / 255 (or v / 255 with negate), p > occupied_thresh -> occupied,
    p < free_thresh -> free, else unknown)."""
    try:
        with open(path) as f:
            meta = yaml.safe_load(f)
    except (OSError, ValueError, yaml.YAMLError) as e:  # ValueError: not UTF-8
        raise MapFormatError("cannot read map yaml %s: %s" % (path, e))
    if not isinstance(meta, dict):
        raise MapFormatError("%s: not a map_server YAML mapping" % path)
    for key in ("image", "resolution", "origin"):
        if key not in meta:
            raise MapFormatError("%s: missing key %r" % (path, key))
    image_path = meta["image"]
    if not os.path.isabs(image_path):
        image_path = os.path.join(os.path.dirname(os.path.abspath(path)), image_path)
    img = read_pgm(image_path)
    negate = int(meta.get("negate", 0))
    occ_t = float(meta.get("occupied_thresh", 0.65))
    free_t = float(meta.get("free_thresh", 0.196))
    p = img.astype(np.float64) / 255.0 if negate else (255.0 - img.astype(np.float64)) / 255.0
    occ = np.full(img.shape, OCC_UNKNOWN, dtype=np.int8)
    occ[p > occ_t] = OCC_OCCUPIED
    occ[p < free_t] = OCC_FREE
    occ = occ[::-1].copy()  # PGM top row -> iy = height - 1
    origin = [float(v) for v in meta["origin"]]
    if len(origin) != 3:
        raise MapFormatError("%s: origin must have 3 values" % path)
    return E2Map(
        resolution=float(meta["resolution"]),
        width=img.shape[1],
        height=img.shape[0],
        occupancy=occ,
        origin=origin,
        path=path,
    )


# ---- .npy helpers -----------------------------------------------------------------------


def _atomic_save_npy(path, array):
    atomic_write(path, lambda f: np.save(f, np.ascontiguousarray(array), allow_pickle=False))


def _le(dtype):
    return np.dtype(dtype).newbyteorder("<")


def initial_emotion(occupancy, resolution, sigma0=SIGMA0, threshold=THRESHOLD):
    """Initial emotion parameters of every occupied cell: (cells int32 [N], params float32 [N, 3])
    with sigma = sigma0 [m] and w = 1 / N_val, N_val = number of occupied cells whose truncated
    Gaussian (cell units, value > threshold, as e2map_core's EmotionField) reaches the cell."""
    import cv2

    occ = np.asarray(occupancy) == OCC_OCCUPIED
    s = float(sigma0) / float(resolution)
    peak = 1.0 / (2.0 * math.pi * s * s)
    cells = np.flatnonzero(occ.ravel()).astype(np.int32)
    if peak <= threshold or cells.size == 0:
        return cells, np.zeros((cells.size, 3), dtype=np.float32)
    r2 = 2.0 * s * s * math.log(peak / threshold)
    r = int(math.floor(math.sqrt(r2)))
    dy, dx = np.mgrid[-r : r + 1, -r : r + 1]
    kernel = ((dx * dx + dy * dy) < r2).astype(np.float32)
    nval = cv2.filter2D(occ.astype(np.float32), -1, kernel, borderType=cv2.BORDER_CONSTANT)
    n = np.rint(nval.ravel()[cells]).astype(np.float64)
    n[n < 1] = 1
    params = np.empty((cells.size, 3), dtype=np.float32)
    params[:, 0] = sigma0
    params[:, 1] = sigma0
    params[:, 2] = (1.0 / n).astype(np.float32)
    return cells, params


def save_e2map(m, directory):
    """Write ``m`` as an E2Map directory (created if needed). Every file goes to ``<name>.tmp``,
    is fsynced and renamed; ``e2map.yaml`` last. Raises MapFormatError on inconsistent data."""
    _check_map(m, where="map to save")
    os.makedirs(directory, exist_ok=True)
    # occupancy.pgm / .yaml (map_server)
    pgm = np.full(m.occupancy.shape, PGM_UNKNOWN, dtype=np.uint8)
    pgm[m.occupancy == OCC_FREE] = PGM_FREE
    pgm[m.occupancy == OCC_OCCUPIED] = PGM_OCCUPIED
    write_pgm(os.path.join(directory, "occupancy.pgm"), pgm[::-1])
    occ_yaml = {
        "image": "occupancy.pgm",
        "resolution": float(m.resolution),
        "origin": [float(v) for v in m.origin],
        "negate": 0,
        "occupied_thresh": 0.65,
        "free_thresh": 0.196,
    }
    atomic_write_bytes(
        os.path.join(directory, "occupancy.yaml"),
        yaml.safe_dump(occ_yaml, default_flow_style=None, sort_keys=False).encode("utf-8"),
    )
    has_features = m.features is not None and m.features.shape[1] > 0
    for name in ("features.npy", "feature_cells.npy"):
        p = os.path.join(directory, name)
        if not has_features and os.path.exists(p):
            os.remove(p)
    if has_features:
        _atomic_save_npy(os.path.join(directory, "features.npy"), np.asarray(m.features).astype(_le(np.float16)))
        _atomic_save_npy(
            os.path.join(directory, "feature_cells.npy"), np.asarray(m.feature_cells).astype(_le(np.int32))
        )
    if m.emotion is None or m.emotion_cells is None:
        cells, params = initial_emotion(
            m.occupancy,
            m.resolution,
            m.emotion_params.get("sigma0", SIGMA0),
            m.emotion_params.get("threshold", THRESHOLD),
        )
    else:
        cells, params = m.emotion_cells, m.emotion
    _atomic_save_npy(os.path.join(directory, "emotion.npy"), np.asarray(params).astype(_le(np.float32)))
    _atomic_save_npy(os.path.join(directory, "emotion_cells.npy"), np.asarray(cells).astype(_le(np.int32)))
    labels_path = os.path.join(directory, "labels.npy")
    if m.labels is not None:
        _atomic_save_npy(labels_path, np.asarray(m.labels).astype(_le(np.uint16)))
    elif os.path.exists(labels_path):
        os.remove(labels_path)
    header = {
        "format": "e2map",
        "version": 1,
        "frame_id": m.frame_id,
        "resolution": float(m.resolution),
        "origin": [float(v) for v in m.origin],
        "width": int(m.width),
        "height": int(m.height),
        "feature_dim": int(m.features.shape[1]) if has_features else 0,
        "encoder": m.encoder if has_features else "",
        "label_names": list(m.label_names),
        "emotion": dict(DEFAULT_EMOTION, **(m.emotion_params or {})),
    }
    atomic_write_bytes(
        os.path.join(directory, "e2map.yaml"),
        yaml.safe_dump(header, default_flow_style=None, sort_keys=False).encode("utf-8"),
    )
    fsync_dir(directory)
    m.path = directory


def _check_map(m, where):
    if not (isinstance(m.resolution, (int, float)) and m.resolution > 0 and math.isfinite(m.resolution)):
        raise MapFormatError("%s: resolution must be > 0, got %r" % (where, m.resolution))
    if int(m.width) <= 0 or int(m.height) <= 0:
        raise MapFormatError("%s: width and height must be > 0" % where)
    if len(m.origin) != 3 or not all(math.isfinite(float(v)) for v in m.origin):
        raise MapFormatError("%s: origin must be 3 finite numbers" % where)
    if abs(float(m.origin[2])) > 1e-9:
        raise MapFormatError("%s: origin yaw must be 0, got %r" % (where, m.origin[2]))
    if m.occupancy.shape != (m.height, m.width):
        raise MapFormatError(
            "%s: occupancy shape %s != (height %d, width %d)" % (where, m.occupancy.shape, m.height, m.width)
        )
    n = m.width * m.height
    if m.features is not None:
        if (
            m.feature_cells is None
            or m.features.ndim != 2
            or m.feature_cells.ndim != 1
            or m.features.shape[0] != m.feature_cells.shape[0]
        ):
            raise MapFormatError("%s: features [M, C] and feature_cells [M] disagree" % where)
        _check_cells(m.feature_cells, n, "%s: feature_cells" % where)
    if m.emotion is not None:
        if (
            m.emotion_cells is None
            or m.emotion.ndim != 2
            or m.emotion.shape[1] != 3
            or m.emotion.shape[0] != m.emotion_cells.shape[0]
        ):
            raise MapFormatError("%s: emotion [N, 3] and emotion_cells [N] disagree" % where)
        _check_cells(m.emotion_cells, n, "%s: emotion_cells" % where)
    if m.labels is not None:
        if m.labels.shape != (m.height, m.width):
            raise MapFormatError("%s: labels shape %s != (%d, %d)" % (where, m.labels.shape, m.height, m.width))
        if m.labels.size and int(np.max(m.labels)) > len(m.label_names):
            raise MapFormatError(
                "%s: labels use id %d but only %d label_names" % (where, int(np.max(m.labels)), len(m.label_names))
            )


def _check_cells(cells, n, where):
    c = np.asarray(cells)
    if c.size == 0:
        return
    if int(c.min()) < 0 or int(c.max()) >= n:
        raise MapFormatError("%s: index out of range [0, %d)" % (where, n))
    if c.size > 1 and not bool(np.all(np.diff(c.astype(np.int64)) > 0)):
        raise MapFormatError("%s: indices must be sorted ascending without duplicates" % where)


def _load_npy(directory, name, dtype, shape, mmap):
    path = os.path.join(directory, name)
    if not os.path.isfile(path):
        raise MapFormatError("%s: file missing" % path)
    try:
        with open(path, "rb") as f:
            version = np.lib.format.read_magic(f)
            if version == (1, 0):
                hshape, fortran, hdtype = np.lib.format.read_array_header_1_0(f)
            elif version == (2, 0):
                hshape, fortran, hdtype = np.lib.format.read_array_header_2_0(f)
            else:
                raise ValueError("unsupported .npy version %s" % (version,))
            offset = f.tell()
        size = os.path.getsize(path)
        expected = offset + int(np.prod(hshape, dtype=np.int64)) * hdtype.itemsize
        if hdtype.hasobject:
            raise ValueError("object arrays are not allowed")
    except Exception as e:  # noqa: BLE001 - ValueError / EOFError / OSError for damaged files
        raise MapFormatError("%s: not a readable .npy file (%s)" % (path, e))
    if size < expected:
        raise MapFormatError("%s: truncated (%d bytes, the header announces %d)" % (path, size, expected))
    if size > expected:
        raise MapFormatError("%s: %d extra bytes after the array" % (path, size - expected))
    if fortran:
        raise MapFormatError("%s: array is not in C order" % path)
    if hdtype != _le(dtype) and not (hdtype == np.dtype(dtype) and np.dtype(dtype).itemsize == 1):
        raise MapFormatError("%s: dtype %s, expected little-endian %s" % (path, hdtype, np.dtype(dtype).name))
    if len(hshape) != len(shape) or any(s is not None and s != g for s, g in zip(shape, hshape)):
        raise MapFormatError(
            "%s: shape %s, expected %s" % (path, tuple(hshape), tuple("M" if s is None else s for s in shape))
        )
    try:
        if mmap and expected > offset:
            return np.memmap(path, dtype=hdtype, mode="r", offset=offset, shape=tuple(hshape), order="C")
        return np.load(path, allow_pickle=False)
    except Exception as e:  # noqa: BLE001 - numpy raises several types for a damaged file
        raise MapFormatError("%s: not a readable .npy file (%s)" % (path, e))


def _read_header(directory):
    """The checked header of an E2Map directory: (header dict, width, height, resolution,
    origin [x, y, yaw], feature_dim). MapFormatError naming e2map.yaml otherwise."""
    hp = os.path.join(directory, "e2map.yaml")
    if not os.path.isfile(hp):
        raise MapFormatError("%s: header missing (not an E2Map directory)" % hp)
    try:
        with open(hp) as f:
            h = yaml.safe_load(f)
    except (OSError, ValueError, yaml.YAMLError) as e:  # ValueError: not UTF-8
        raise MapFormatError("%s: unreadable header (%s)" % (hp, e))
    if not isinstance(h, dict):
        raise MapFormatError("%s: header is not a mapping" % hp)
    if h.get("format") != "e2map":
        raise MapFormatError("%s: format must be 'e2map', got %r" % (hp, h.get("format")))
    if h.get("version") not in (1, 2):
        raise MapFormatError("%s: unsupported version %r (this reader knows 1 and 2)" % (hp, h.get("version")))
    if h["version"] == 2:
        _check_generation(directory, hp, h)
    try:
        width, height = int(h["width"]), int(h["height"])
        resolution = float(h["resolution"])
        origin = [float(v) for v in h["origin"]]
        feature_dim = int(h.get("feature_dim") or 0)
    except (KeyError, TypeError, ValueError) as e:
        raise MapFormatError("%s: bad or missing geometry key (%s)" % (hp, e))
    if width <= 0 or height <= 0 or not (resolution > 0) or not math.isfinite(resolution) or feature_dim < 0:
        raise MapFormatError("%s: width/height/resolution must be > 0 and feature_dim >= 0" % hp)
    if len(origin) == 2:
        origin.append(0.0)
    if len(origin) != 3:
        raise MapFormatError("%s: origin must have 2 or 3 numbers, got %d" % (hp, len(origin)))
    if not all(math.isfinite(v) for v in origin) or abs(origin[2]) > 1e-9:
        raise MapFormatError("%s: origin must be finite and its yaw must be 0, got %r" % (hp, origin))
    given = h.get("emotion") or {}
    if not isinstance(given, dict):
        raise MapFormatError("%s: 'emotion' must be a mapping" % hp)
    return h, width, height, resolution, origin, feature_dim


def _name(h, role):
    """File name of a part: listed in a version-2 header (None if not listed), else plain."""
    if h.get("version") == 2:
        e = (h.get("files") or {}).get(role)
        return None if e is None else str(e["name"])
    return _PLAIN[role]


def _read_occupancy(directory, width, height, resolution, origin, h):
    """occupancy.yaml + its image, checked against the header's geometry."""
    occ_yaml = os.path.join(directory, _name(h, "occupancy_yaml") or "occupancy.yaml")
    grid = load_map_server_yaml(occ_yaml)
    if grid.occupancy.shape != (height, width):
        raise MapFormatError(
            "%s: occupancy image is %dx%d, header says %dx%d" % (occ_yaml, grid.width, grid.height, width, height)
        )
    if abs(grid.resolution - resolution) > 1e-9 or any(abs(a - b) > 1e-9 for a, b in zip(grid.origin, origin)):
        raise MapFormatError(
            "%s: resolution/origin (%g, %s) differ from the header's (%g, %s)"
            % (occ_yaml, grid.resolution, grid.origin, resolution, origin)
        )
    return grid.occupancy


def _read_emotion(directory, occupancy, resolution, emotion_params, h):
    """(emotion_cells, emotion) from emotion.npy + emotion_cells.npy, or the initial state
    (sigma0, w = 1 / N_val) when the map has none yet."""
    en, cn = _name(h, "emotion"), _name(h, "emotion_cells")
    has_e = [os.path.isfile(os.path.join(directory, n)) for n in (en, cn)]
    if has_e[0] != has_e[1]:
        present, absent = ("emotion.npy", "emotion_cells.npy") if has_e[0] else ("emotion_cells.npy", "emotion.npy")
        raise MapFormatError("%s: %s present without %s" % (directory, present, absent))
    if not has_e[0]:
        return initial_emotion(
            occupancy, resolution, float(emotion_params["sigma0"]), float(emotion_params["threshold"])
        )
    emotion = _load_npy(directory, en, np.float32, (None, 3), False)
    emotion_cells = _load_npy(directory, cn, np.int32, (emotion.shape[0],), False)
    occupied = np.flatnonzero(occupancy.ravel() == OCC_OCCUPIED)
    if emotion_cells.shape[0] != occupied.size or not np.array_equal(emotion_cells, occupied):
        raise MapFormatError(
            "%s: must list exactly the %d occupied cells of occupancy.pgm (it lists %d)"
            % (os.path.join(directory, cn), occupied.size, emotion_cells.shape[0])
        )
    if emotion.size and (not np.all(np.isfinite(emotion)) or np.any(emotion[:, :2] <= 0) or np.any(emotion[:, 2] < 0)):
        raise MapFormatError("%s: sigmas must be finite and > 0, w finite and >= 0" % os.path.join(directory, en))
    return emotion_cells, emotion


def load_e2map(directory, mmap=True):
    """Load an E2Map directory; ``mmap=True`` memory-maps features.npy (read only).
    Raises MapFormatError naming the file and the problem."""
    h, width, height, resolution, origin, feature_dim = _read_header(directory)
    occupancy = _read_occupancy(directory, width, height, resolution, origin, h)
    features = feature_cells = None
    if feature_dim > 0:
        fn, fcn = _name(h, "features"), _name(h, "feature_cells")
        if fn is None or fcn is None:
            raise MapFormatError("%s: feature_dim > 0 but no features listed" % os.path.join(directory, "e2map.yaml"))
        features = _load_npy(directory, fn, np.float16, (None, feature_dim), mmap)
        feature_cells = _load_npy(directory, fcn, np.int32, (features.shape[0],), False)
    emotion_params = dict(DEFAULT_EMOTION)
    emotion_params.update({k: v for k, v in (h.get("emotion") or {}).items() if v is not None})
    emotion_cells, emotion = _read_emotion(directory, occupancy, resolution, emotion_params, h)
    labels = None
    label_names = [str(s) for s in (h.get("label_names") or [])]
    ln = _name(h, "labels")
    if (ln is not None and os.path.isfile(os.path.join(directory, ln))) or label_names:
        labels = _load_npy(directory, ln or "labels.npy", np.uint16, (height, width), False)
    replay = _replay_journal(directory, h, emotion_cells, emotion)
    m = E2Map(
        resolution=resolution,
        width=width,
        height=height,
        occupancy=occupancy,
        origin=origin,
        frame_id=str(h.get("frame_id") or "map"),
        features=features,
        feature_cells=feature_cells,
        encoder=str(h.get("encoder") or ""),
        emotion=emotion,
        emotion_cells=emotion_cells,
        labels=labels,
        label_names=label_names,
        emotion_params=emotion_params,
        path=directory,
        **replay,
    )
    _check_map(m, where=directory)
    return m
