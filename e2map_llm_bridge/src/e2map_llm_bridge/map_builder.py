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

from .e2map_io import OCC_OCCUPIED, E2Map, save_e2map
from .errors import BridgeError, ConfigError, EncoderError

__all__ = ["Frame", "FrameError", "MapBuilder", "MappingSettings", "load_mapping_settings"]


class FrameError(BridgeError):
    """A camera frame that cannot be integrated (the frame is skipped, the map unchanged)."""

    code = "frame"


@dataclass
class MappingSettings:
    """Every parameter of the map builder (config/mapping.yaml documents each one)."""

    resolution: float = 0.05  #: m per cell
    origin: tuple = (0.0, 0.0)  #: map-frame (x, y) [m] of cell (0, 0)'s corner
    size: tuple = (8.0, 8.0)  #: extent (x, y) [m] of the grid
    frame_id: str = "map"
    encoder: str = "labels"  #: pixel encoder: labels | onnx | a registered name
    encoder_model: str = ""  #: onnx: the model directory (encoder.yaml, models, tokenizer)
    ignore_labels: tuple = ("sky",)  #: labels encoder: labels whose pixels get no feature
    min_depth: float = 0.15  #: m, closer returns are dropped
    max_depth: float = 6.0  #: m, farther returns are dropped (their rays still carve up to it)
    pixel_stride: int = 1  #: use every n-th pixel in both directions
    voxel_size: float = 0.05  #: m, PCL voxel grid leaf before OctoMap insertion
    octree_resolution: float = 0.05  #: m, OctoMap voxel edge
    band_min_z: float = 0.05  #: m, lowest voxel height that marks a cell occupied
    band_max_z: float = 1.9  #: m, highest (the robot's height)
    carve_free_space: bool = True  #: OctoMap ray casting clears voxels the rays pass through
    morphology_cells: int = 1  #: OpenCV open/close kernel radius [cells] on the occupancy (0 = off)
    min_frame_interval: float = 0.0  #: s, live/bag: skip frames closer than this to the last one

    def validate(self):
        def positive(name):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ConfigError("mapping.%s must be a finite number > 0, got %r" % (name, v))

        for name in ("resolution", "max_depth", "voxel_size", "octree_resolution"):
            positive(name)
        if not (0 <= self.min_depth < self.max_depth):
            raise ConfigError("mapping.min_depth must be >= 0 and < max_depth")
        if not self.band_min_z < self.band_max_z:
            raise ConfigError("mapping.band_min_z must be < band_max_z")
        if int(self.pixel_stride) < 1:
            raise ConfigError("mapping.pixel_stride must be >= 1")
        for name in ("origin", "size"):
            v = getattr(self, name)
            if len(v) != 2 or not all(isinstance(x, (int, float)) and math.isfinite(x) for x in v):
                raise ConfigError("mapping.%s must be two finite numbers [x, y]" % name)
        if min(self.size) <= 0:
            raise ConfigError("mapping.size must be > 0 in both directions")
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
    known = {f.name for f in fields(MappingSettings)}
    unknown = sorted(set(data) - known)
    if unknown:
        raise ConfigError("unknown mapping settings: %s (known: %s)" % (", ".join(unknown), ", ".join(sorted(known))))
    for key in ("origin", "size", "ignore_labels"):
        if key in data:
            data[key] = tuple(data[key])
    return MappingSettings(**data).validate()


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


class MapBuilder(object):
    """``MapBuilder(settings, encoder).add(frame)`` per frame, then ``to_e2map()`` / ``save(dir)``."""

    def __init__(self, settings, encoder):
        self.settings = settings.validate()
        self.encoder = encoder
        core = _core()
        cfg = core.MapBuilderConfig()
        s = self.settings
        values = {
            "resolution": s.resolution,
            "origin_x": float(s.origin[0]),
            "origin_y": float(s.origin[1]),
            "width": s.width,
            "height": s.height,
            "min_depth": s.min_depth,
            "max_depth": s.max_depth,
            "pixel_stride": int(s.pixel_stride),
            "voxel_size": s.voxel_size,
            "octree_resolution": s.octree_resolution,
            "band_min_z": s.band_min_z,
            "band_max_z": s.band_max_z,
            "carve_free_space": bool(s.carve_free_space),
            "morphology_cells": int(s.morphology_cells),
        }
        for key, value in values.items():
            if hasattr(cfg, key):
                setattr(cfg, key, value)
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
        h, w = frame.depth.shape
        fx, fy, cx, cy = (float(v) for v in frame.K)
        intr = self._core.CameraIntrinsics(w, h, fx, fy, cx, cy)
        try:
            stats = self._builder.integrate(
                np.ascontiguousarray(frame.depth, dtype=np.float32),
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

    def to_e2map(self):
        """The E2Map so far: occupancy, float16 features of the observed cells, labels (labels
        encoder) and the header fields; emotion is initialised by the writer."""
        s = self.settings
        occ = np.asarray(self._builder.occupancy(), dtype=np.int8)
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
