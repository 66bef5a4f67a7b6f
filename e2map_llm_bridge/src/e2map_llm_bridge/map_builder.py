"""The map builder's Python side: frames in, an E2Map directory out (Kim et al. 2024, Sec. III-A).

The geometry runs in C++ (e2map_core's mapping library through the ``e2map_mapping``
binding: back-projection, PCL filtering, OctoMap integration with free-space carving,
projection to the occupancy grid, view-weighted feature averaging). This module checks each
frame, runs the pixel encoder (pixel_encoders.py), feeds the core, and writes the result
with the E2Map writer (e2map_io.save_e2map: atomic per file, header last). ROS-free: the
live node and the bag tool (e2map_llm_bridge_ros.mapping) turn messages and tf into
:class:`Frame` objects.

A bad frame raises :class:`FrameError` naming the problem (topic, frame, size) and leaves the
map as it was: the caller logs it and goes on with the next frame.
"""

import math
import os
from dataclasses import dataclass, field, fields
from typing import Dict, Optional

import numpy as np
import yaml

from .e2map_io import OCC_OCCUPIED, OCC_UNKNOWN, E2Map, save_e2map
from .errors import BridgeError, ConfigError, EncoderError

__all__ = ["Frame", "FrameError", "MapBuilder", "MappingSettings", "load_mapping_settings", "pixel_encoder_for"]


class FrameError(BridgeError):
    """A camera frame that cannot be integrated (the frame is skipped, the map unchanged)."""

    code = "frame"


#: Fields of the C++ core's MapBuilderConfig (e2map_core/include/e2map_core/mapping/
#: map_builder_config.hpp documents each; test_mapping_pipeline checks this list against the
#: binding). A settings key from this list is passed to the core as it is; the grid geometry
#: (origin, size -> width, height) comes from the Python-level keys.
CORE_KEYS = (
    "min_depth",
    "max_depth",
    "pixel_stride",
    "filter_min_z",
    "filter_max_z",
    "voxel_size",
    "octomap_resolution",
    "prob_hit",
    "prob_miss",
    "clamping_min",
    "clamping_max",
    "occupied_threshold",
    "carve_free_space",
    "max_ray_length",
    "insertion",
    "carve_voxel_size",
    "band_min_z",
    "band_max_z",
    "free_max_z",
    "close_cells",
    "open_cells",
    "feature_depth_power",
    "surface_offset",
)


#: Values of the core's ``insertion`` (how a scan's voxel keys are collected; README of e2map_core).
INSERTION_MODES = ("scan_keys", "octomap_discrete", "octomap_rays")


@dataclass
class MappingSettings:
    """The map builder's parameters (config/mapping.yaml documents each one): the grid and the
    encoder here, the geometry in ``core`` (keys of :data:`CORE_KEYS`; absent keys keep the
    C++ defaults, and the core validates the values)."""

    resolution: float = 0.05  #: m per cell
    origin: tuple = (0.0, 0.0)  #: map-frame (x, y) [m] of cell (0, 0)'s corner
    size: tuple = (8.0, 8.0)  #: extent (x, y) [m] of the grid
    frame_id: str = "map"
    encoder: str = "labels"  #: pixel encoder: labels | onnx | a registered name
    encoder_model: str = ""  #: onnx: the model directory (encoder.yaml, models, tokenizer)
    ignore_labels: tuple = ("sky",)  #: labels encoder: labels whose pixels get no feature
    min_frame_interval: float = 0.0  #: s, live/bag: skip frames closer than this to the last one
    fill_enclosed_max_area: float = 4.0  #: m^2, unknown regions enclosed by occupied cells up to this
    #: area become occupied (the unseen inside of furniture); 0 = off
    fill_enclosed_min_boundary: float = 0.5  #: share of such a region's boundary that must be occupied
    mask_labels: tuple = ("robot",)  #: depth pixels of these segmentation labels are dropped (own body)
    core: dict = field(default_factory=dict)  #: MapBuilderConfig fields (CORE_KEYS)

    def validate(self):
        r = self.resolution
        if not (isinstance(r, (int, float)) and math.isfinite(r) and r > 0):
            raise ConfigError("mapping.resolution must be a finite number > 0, got %r" % (r,))
        for name in ("origin", "size"):
            v = getattr(self, name)
            if len(v) != 2 or not all(isinstance(x, (int, float)) and math.isfinite(x) for x in v):
                raise ConfigError("mapping.%s must be two finite numbers [x, y]" % name)
        if min(self.size) <= 0:
            raise ConfigError("mapping.size must be > 0 in both directions")
        a = self.fill_enclosed_max_area
        if not (isinstance(a, (int, float)) and math.isfinite(a) and a >= 0):
            raise ConfigError("mapping.fill_enclosed_max_area must be a finite number >= 0, got %r" % (a,))
        b = self.fill_enclosed_min_boundary
        if not (isinstance(b, (int, float)) and 0.0 <= b <= 1.0):
            raise ConfigError("mapping.fill_enclosed_min_boundary must be in [0, 1], got %r" % (b,))
        unknown = sorted(set(self.core) - set(CORE_KEYS))
        if unknown:
            raise ConfigError("unknown mapping settings: %s" % ", ".join(unknown))
        for key, value in self.core.items():
            if key == "insertion":
                if value not in INSERTION_MODES:
                    raise ConfigError(
                        "mapping.insertion must be one of %s, got %r" % (", ".join(INSERTION_MODES), value)
                    )
            elif key == "carve_free_space":
                if not isinstance(value, bool):
                    raise ConfigError("mapping.carve_free_space must be true or false, got %r" % (value,))
            elif isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ConfigError("mapping.%s must be a finite number, got %r" % (key, value))
        return self

    @property
    def width(self):
        return int(round(self.size[0] / self.resolution))

    @property
    def height(self):
        return int(round(self.size[1] / self.resolution))


def load_mapping_settings(path="", overrides=None):
    """Settings from a YAML file (top-level keys or a ``mapping:`` section) plus overrides;
    unknown keys are an error naming them."""
    data = {}
    if path:
        if not os.path.isfile(path):
            raise ConfigError("mapping settings file not found: %s" % path)
        with open(path) as fh:
            try:
                data = yaml.safe_load(fh) or {}
            except yaml.YAMLError as exc:
                raise ConfigError("%s: not valid YAML: %s" % (path, exc))
        data = data.get("mapping", data)
    data = dict(data, **(overrides or {}))
    own = {f.name for f in fields(MappingSettings)} - {"core"}
    unknown = sorted(set(data) - own - set(CORE_KEYS))
    if unknown:
        known = ", ".join(sorted(own | set(CORE_KEYS)))
        raise ConfigError("unknown mapping settings: %s (known: %s)" % (", ".join(unknown), known))
    kwargs = {k: v for k, v in data.items() if k in own}
    for key in ("origin", "size", "ignore_labels", "mask_labels"):
        if key in kwargs:
            kwargs[key] = tuple(kwargs[key])
    kwargs["core"] = {k: v for k, v in data.items() if k in CORE_KEYS}
    return MappingSettings(**kwargs).validate()


@dataclass
class Frame:
    """One RGB-D frame with its pose. ``depth`` float32 [h, w] metres along the optical axis
    (NaN / 0 = no return); ``K`` (fx, fy, cx, cy); ``pose`` float64 [4, 4], the camera's
    optical frame (z forward, x right, y down) in the map frame."""

    stamp: float
    depth: np.ndarray
    K: tuple
    pose: np.ndarray
    rgb: Optional[np.ndarray] = None
    segmentation: Optional[np.ndarray] = None
    segmentation_labels: Dict[int, str] = field(default_factory=dict)


def pixel_encoder_for(settings):
    """The pixel encoder the settings name: ``onnx`` with its model directory, ``labels`` told to
    give no feature to ``ignore_labels`` and ``mask_labels`` (the robot's own pixels), any
    other registered name with its defaults. Shared by the live node and the bag tool."""
    from .pixel_encoders import make_pixel_encoder

    opts = {}
    if settings.encoder == "onnx":
        opts["model_dir"] = settings.encoder_model
    elif settings.encoder == "labels":
        opts["ignore_labels"] = tuple(settings.ignore_labels) + tuple(settings.mask_labels)
    return make_pixel_encoder(settings.encoder, **opts)


def _core():
    try:
        import e2map_mapping
    except ImportError as exc:
        raise ConfigError(
            "the e2map_mapping module (e2map_core's C++ map builder) is not importable: %s; "
            "build the workspace (make build) and source its setup file (source $(make -s env))" % exc
        )
    return e2map_mapping


def check_frame(frame):
    """FrameError unless the frame's arrays and pose are usable (before anything is changed)."""
    depth = np.asarray(frame.depth)
    if depth.ndim != 2 or depth.dtype != np.float32:
        raise FrameError("depth must be float32 [h, w] metres, got %s %s" % (depth.dtype, depth.shape))
    if len(frame.K) != 4 or not all(math.isfinite(v) and v > 0 for v in frame.K):
        raise FrameError("camera intrinsics must be four finite positive numbers fx fy cx cy, got %r" % (frame.K,))
    pose = np.asarray(frame.pose, dtype=np.float64)
    if pose.shape != (4, 4) or not np.all(np.isfinite(pose)):
        raise FrameError("camera pose must be a finite 4x4 matrix")
    rot = pose[:3, :3]
    if not np.allclose(rot @ rot.T, np.eye(3), atol=1e-4) or abs(np.linalg.det(rot) - 1) > 1e-4:
        raise FrameError("camera pose rotation is not a rotation matrix")
    for name in ("segmentation", "rgb"):
        img = getattr(frame, name)
        if img is not None and np.asarray(img).shape[:2] != depth.shape:
            raise FrameError(
                "%s image is %s but depth is %s (register them first)" % (name, np.asarray(img).shape[:2], depth.shape)
            )


def fill_enclosed_unknown(occ, max_cells, min_occupied_boundary=0.5):
    """Unknown regions (8-connected, at most ``max_cells`` cells) whose boundary inside the
    grid is mostly occupied (at least ``min_occupied_boundary`` of the boundary cells) become
    occupied: the inside of a solid object or of a wall, which no ray reaches (its faces are
    seen, its inside is not). Unseen floor is bounded by free cells and stays unknown."""
    if max_cells <= 0:
        return occ
    import cv2

    unknown = (occ == OCC_UNKNOWN).astype(np.uint8)
    n, comp, stats, _ = cv2.connectedComponentsWithStats(unknown, connectivity=8)
    out = occ.copy()
    kernel = np.ones((3, 3), np.uint8)
    h, w = occ.shape
    for k in range(1, n):
        x, y, cw, ch, area = stats[k]
        if area > max_cells:
            continue
        y0, y1, x0, x1 = max(y - 1, 0), min(y + ch + 1, h), max(x - 1, 0), min(x + cw + 1, w)
        mask = (comp[y0:y1, x0:x1] == k).astype(np.uint8)
        ring = (cv2.dilate(mask, kernel) > 0) & (mask == 0)
        values = occ[y0:y1, x0:x1][ring]
        if values.size and np.mean(values == OCC_OCCUPIED) >= min_occupied_boundary:
            out[y0:y1, x0:x1][mask > 0] = OCC_OCCUPIED
    return out


class MapBuilder(object):
    """``MapBuilder(settings, encoder).add(frame)`` per frame, then ``to_e2map()`` / ``save(dir)``."""

    def __init__(self, settings, encoder):
        self.settings = settings.validate()
        self.encoder = encoder
        core = _core()
        cfg = core.MapBuilderConfig()
        s = self.settings
        cfg.resolution = float(s.resolution)
        cfg.origin_x, cfg.origin_y = float(s.origin[0]), float(s.origin[1])
        cfg.width, cfg.height = s.width, s.height
        for key, value in s.core.items():
            if key == "insertion":
                value = getattr(core.InsertionMode, value.upper())
            setattr(cfg, key, value)
        try:
            cfg.validate()
        except ValueError as exc:
            raise ConfigError("mapping: %s" % exc)
        self._core = core
        self._builder = core.MapBuilder(cfg, int(encoder.dim))
        self.frames = 0
        self.skipped = 0
        self.last_stamp = None

    def add(self, frame):
        """Integrate one frame; FrameError (map unchanged) if it is unusable. Returns the core's
        statistics dict."""
        try:
            check_frame(frame)
            feats = self.encoder.encode(frame)
        except (FrameError, EncoderError) as exc:
            self.skipped += 1
            raise FrameError(exc.message)
        depth = np.ascontiguousarray(frame.depth, dtype=np.float32)
        if self.settings.mask_labels and frame.segmentation is not None and frame.segmentation_labels:
            own = [i for i, lbl in frame.segmentation_labels.items() if lbl in self.settings.mask_labels]
            if own:
                depth = np.where(np.isin(frame.segmentation, own), np.float32(np.nan), depth)
        h, w = depth.shape
        fx, fy, cx, cy = (float(v) for v in frame.K)
        intr = self._core.CameraIntrinsics(w, h, fx, fy, cx, cy)
        try:
            stats = self._builder.integrate(
                depth,
                intr,
                np.ascontiguousarray(frame.pose, dtype=np.float64),
                **feats,
            )
        except ValueError as exc:
            self.skipped += 1
            raise FrameError(str(exc))
        self.frames += 1
        self.last_stamp = frame.stamp
        return stats

    def occupancy(self):
        """The occupancy grid so far, int8 [height, width] (row 0 at the origin), with the
        enclosed unknown regions filled (cheaper than to_e2map: no features)."""
        s = self.settings
        return fill_enclosed_unknown(
            np.asarray(self._builder.occupancy(), dtype=np.int8),
            int(s.fill_enclosed_max_area / (s.resolution * s.resolution)),
            s.fill_enclosed_min_boundary,
        )

    def to_e2map(self):
        """The E2Map so far: occupancy, float16 features of the observed cells, labels (labels
        encoder) and the header fields; emotion is initialised by the writer."""
        s = self.settings
        occ = self.occupancy()
        cells, feats = self._builder.features()
        label_names = list(getattr(self.encoder, "label_names", []))
        labels = None
        if label_names:
            labels = np.asarray(self._builder.label_ids(), dtype=np.uint16)
            labels = np.where(occ == OCC_OCCUPIED, labels, 0).astype(np.uint16)
        return E2Map(
            resolution=s.resolution,
            width=s.width,
            height=s.height,
            occupancy=occ,
            origin=[float(s.origin[0]), float(s.origin[1]), 0.0],
            frame_id=s.frame_id,
            features=np.asarray(feats, dtype=np.float16) if len(cells) else None,
            feature_cells=np.asarray(cells, dtype=np.int32) if len(cells) else None,
            encoder=self.encoder.text_encoder if len(cells) else "",
            labels=labels,
            label_names=label_names if labels is not None else [],
        )

    def save(self, directory):
        """Write the E2Map directory atomically (see e2map_io.save_e2map); returns the E2Map."""
        if self.frames == 0:
            raise FrameError("no frame was integrated: nothing to save to %s" % directory)
        m = self.to_e2map()
        save_e2map(m, directory)
        return m
