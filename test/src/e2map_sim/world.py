"""The world file (config/worlds/*.yaml): the room, its objects and the robot, ROS-free.

`load_world(path)` reads and validates it; every error names the file and the key.
"""

import json
import math
import os
import tempfile
from dataclasses import dataclass, field
from typing import List, Optional, Tuple

import numpy as np
import yaml


class WorldError(ValueError):
    """A world file that cannot be used; the message names the file and the key."""


@dataclass
class Hinge:
    """A hinge about the vertical axis through `axis` (x, y) [m], joint range [rad]."""

    axis: Tuple[float, float]
    range: Tuple[float, float]
    damping: float = 5.0


@dataclass
class WorldObject:
    """One named body of the room: a box of `size` (sx, sy, sz) standing at height `z`."""

    name: str
    label: str
    center: Tuple[float, float]
    size: Tuple[float, float, float]
    z: float = 0.0
    yaw: float = 0.0
    rgba: Tuple[float, float, float, float] = (0.7, 0.7, 0.7, 1.0)
    visual_margin: float = 0.0
    hinge: Optional[Hinge] = None

    def footprint(self):
        """4x2 array of the corners of the footprint in the map frame, counter-clockwise."""
        hx, hy = self.size[0] / 2.0, self.size[1] / 2.0
        local = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        rot = np.array([[c, -s], [s, c]])
        return local @ rot.T + np.asarray(self.center, dtype=float)


@dataclass
class Camera:
    """Pinhole RGB-D camera mounted on the base (camera_link in base_link, pitched down)."""

    width: int
    height: int
    fovy: float  # deg
    xyz: Tuple[float, float, float]
    pitch: float
    near: float
    far: float

    def intrinsics(self):
        """(fx, fy, cx, cy) in pixels, ROS convention (pixel centres at integer coordinates)."""
        fy = (self.height / 2.0) / math.tan(math.radians(self.fovy) / 2.0)
        return fy, fy, (self.width - 1) / 2.0, (self.height - 1) / 2.0


@dataclass
class Laser:
    """Planar 360-degree laser mounted on the base."""

    rays: int
    range_min: float
    range_max: float
    xyz: Tuple[float, float, float]


@dataclass
class Robot:
    """Differential-drive base: start pose, collision cylinder, limits and sensors."""

    start: Tuple[float, float, float]  # x, y, yaw
    radius: float
    height: float
    v_max: float
    w_max: float
    a_max: float
    alpha_max: float
    camera: Camera
    laser: Laser


@dataclass
class World:
    """The room: size (x, y) [m], objects in drawing order, floor colour and the robot."""

    name: str
    size: Tuple[float, float]
    objects: List[WorldObject]
    robot: Robot
    timestep: float = 0.005
    floor_rgba: Tuple[float, float, float, float] = (0.6, 0.6, 0.6, 1.0)
    path: str = ""
    labels: List[str] = field(default_factory=list)

    def object(self, name):
        """The object of that body name (KeyError if none)."""
        for o in self.objects:
            if o.name == name:
                return o
        raise KeyError(name)

    def ground_truth(self):
        """{"objects": [{"label", "name", "centre", "footprint"}]} of every object, walls included."""
        return {
            "objects": [
                {
                    "label": o.label,
                    "name": o.name,
                    "centre": [float(o.center[0]), float(o.center[1])],
                    "footprint": [[float(x), float(y)] for x, y in o.footprint()],
                }
                for o in self.objects
            ]
        }


def write_ground_truth(world, path):
    """Writes world.ground_truth() as JSON to path atomically (temporary file, then rename)."""
    directory = os.path.dirname(os.path.abspath(path))
    os.makedirs(directory, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".ground_truth.", dir=directory)
    try:
        with os.fdopen(fd, "w") as fh:
            json.dump(world.ground_truth(), fh, indent=1)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


class _Reader:
    """Typed access to a YAML mapping; errors name the file and the dotted key."""

    def __init__(self, data, where, source):
        if not isinstance(data, dict):
            raise WorldError("%s: '%s' must be a mapping" % (source, where or "<top>"))
        self.data, self.where, self.source = data, where, source

    def key(self, k):
        return "%s.%s" % (self.where, k) if self.where else k

    def fail(self, k, what):
        raise WorldError("%s: '%s' %s" % (self.source, self.key(k), what))

    def has(self, k):
        return k in self.data

    def sub(self, k, default=None):
        if k not in self.data:
            if default is None:
                self.fail(k, "is missing")
            return _Reader(default, self.key(k), self.source)
        return _Reader(self.data[k], self.key(k), self.source)

    def num(self, k, default=None, positive=False, nonneg=False):
        if k not in self.data:
            if default is None:
                self.fail(k, "is missing")
            return float(default)
        v = self.data[k]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            self.fail(k, "must be a number, got %r" % (v,))
        if positive and v <= 0:
            self.fail(k, "must be > 0, got %r" % (v,))
        if nonneg and v < 0:
            self.fail(k, "must be >= 0, got %r" % (v,))
        return float(v)

    def vec(self, k, n, default=None, positive=False):
        if k not in self.data:
            if default is None:
                self.fail(k, "is missing")
            return tuple(default)
        v = self.data[k]
        ok = isinstance(v, (list, tuple)) and len(v) == n
        ok = ok and all(isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in v)
        if not ok:
            self.fail(k, "must be a list of %d numbers, got %r" % (n, v))
        if positive and any(x <= 0 for x in v):
            self.fail(k, "must hold positive numbers, got %r" % (v,))
        return tuple(float(x) for x in v)

    def text(self, k, default=None):
        if k not in self.data:
            if default is None:
                self.fail(k, "is missing")
            return default
        v = self.data[k]
        if not isinstance(v, str) or not v.strip():
            self.fail(k, "must be a non-empty string, got %r" % (v,))
        return v


def _parse_object(r):
    hinge = None
    if r.has("hinge"):
        h = r.sub("hinge")
        lo, hi = h.vec("range", 2)
        if lo > hi:
            h.fail("range", "must be [low, high] with low <= high")
        hinge = Hinge(h.vec("axis", 2), (lo, hi), h.num("damping", 5.0, nonneg=True))
    return WorldObject(
        name=r.text("name"),
        label=r.text("label"),
        center=r.vec("center", 2),
        size=r.vec("size", 3, positive=True),
        z=r.num("z", 0.0, nonneg=True),
        yaw=r.num("yaw", 0.0),
        rgba=r.vec("rgba", 4, (0.7, 0.7, 0.7, 1.0)),
        visual_margin=r.num("visual_margin", 0.0, nonneg=True),
        hinge=hinge,
    )


def _parse_robot(r):
    st, lim, cam, las = r.sub("start"), r.sub("limits"), r.sub("camera"), r.sub("laser")
    camera = Camera(
        width=int(cam.num("width", positive=True)),
        height=int(cam.num("height", positive=True)),
        fovy=cam.num("fovy", positive=True),
        xyz=cam.vec("xyz", 3),
        pitch=cam.num("pitch", 0.0),
        near=cam.num("near", 0.05, positive=True),
        far=cam.num("far", 12.0, positive=True),
    )
    if camera.fovy >= 180.0:
        cam.fail("fovy", "must be below 180 deg")
    if camera.far <= camera.near:
        cam.fail("far", "must be larger than near")
    laser = Laser(
        rays=int(las.num("rays", positive=True)),
        range_min=las.num("range_min", nonneg=True),
        range_max=las.num("range_max", positive=True),
        xyz=las.vec("xyz", 3),
    )
    if laser.range_max <= laser.range_min:
        las.fail("range_max", "must be larger than range_min")
    return Robot(
        start=(st.num("x"), st.num("y"), st.num("yaw", 0.0)),
        radius=r.num("radius", positive=True),
        height=r.num("height", 0.4, positive=True),
        v_max=lim.num("v", positive=True),
        w_max=lim.num("w", positive=True),
        a_max=lim.num("a", positive=True),
        alpha_max=lim.num("alpha", positive=True),
        camera=camera,
        laser=laser,
    )


def world_from_dict(data, source="<world>"):
    """World of an already parsed YAML mapping; source names it in the errors."""
    top = _Reader(data, "", source)
    sx, sy = top.vec("size", 2, positive=True)
    raw = top.data.get("objects")
    if not isinstance(raw, list) or not raw:
        top.fail("objects", "must be a non-empty list")
    objects = [_parse_object(_Reader(o, "objects[%d]" % i, source)) for i, o in enumerate(raw)]
    seen = set()
    for i, o in enumerate(objects):
        if o.name in seen:
            raise WorldError("%s: 'objects[%d].name' %r is not unique" % (source, i, o.name))
        seen.add(o.name)
        if o.name in ("floor", "robot"):
            raise WorldError("%s: 'objects[%d].name' %r is reserved" % (source, i, o.name))
    robot = _parse_robot(top.sub("robot"))
    x, y, _ = robot.start
    if not (robot.radius <= x <= sx - robot.radius and robot.radius <= y <= sy - robot.radius):
        raise WorldError("%s: 'robot.start' (%g, %g) is outside the room" % (source, x, y))
    labels = []
    for o in objects:
        if o.label not in labels:
            labels.append(o.label)
    return World(
        name=top.text("name", "world"),
        size=(sx, sy),
        objects=objects,
        robot=robot,
        timestep=top.num("timestep", 0.005, positive=True),
        floor_rgba=top.sub("floor", {}).vec("rgba", 4, (0.6, 0.6, 0.6, 1.0)),
        path=source,
        labels=labels,
    )


def load_world(path):
    """World of the YAML file at path; raises WorldError naming the file and the key."""
    try:
        with open(path) as fh:
            data = yaml.safe_load(fh)
    except OSError as e:
        raise WorldError("%s: cannot read: %s" % (path, e.strerror)) from e
    except yaml.YAMLError as e:
        raise WorldError("%s: not valid YAML: %s" % (path, e)) from e
    return world_from_dict(data, os.path.abspath(path))


def default_world_path():
    """config/worlds/room.yaml of this checkout (test/src/e2map_sim -> repository root)."""
    here = os.path.dirname(os.path.abspath(__file__))
    return os.path.normpath(os.path.join(here, "..", "..", "..", "config", "worlds", "room.yaml"))
