"""The laser points of an event's object that the map does not explain (no ROS).

At an event caused by a persistent object the map lacks (a danger sign placed after mapping),
the reflection node sends the object's observed points with the update request so that
e2map_server merges them into the E2Map as a new object (``~novel_objects: merge``). This
module picks those points: the scan nearest the event in the map frame, minus every point
within ``tolerance`` of an occupied cell of the current occupancy grid, restricted to a
``radius`` around the event's object position (or, without one, to the cluster of points
nearest the robot).

Grids follow nav_msgs/OccupancyGrid: row-major ``data[iy * width + ix]``, cell (0, 0) at the
origin, values 0 free, 100 occupied, -1 unknown (>= 50 counts as occupied). Points are (N, 2)
arrays [m].
"""

import math
from dataclasses import dataclass
from typing import Optional, Sequence, Tuple

import numpy as np

#: Points farther than this from every occupied cell are unexplained by the map [m].
DEFAULT_TOLERANCE = 0.1
#: Points kept around the object position (or the cluster's point nearest the robot) [m].
DEFAULT_RADIUS = 0.6
#: Two unexplained points closer than this belong to one cluster [m].
DEFAULT_CLUSTER_GAP = 0.15


@dataclass
class Grid:
    """An occupancy grid (nav_msgs/OccupancyGrid without ROS)."""

    width: int
    height: int
    resolution: float  #: [m/cell]
    origin_x: float  #: [m]
    origin_y: float  #: [m]
    data: Sequence[int]  #: row-major occupancy values

    def occupied_mask(self):
        """(height, width) bool array of the occupied cells (value >= 50)."""
        a = np.asarray(self.data, dtype=np.int16).reshape(self.height, self.width)
        return a >= 50


def scan_to_points(ranges, angle_min, angle_increment, range_min, range_max):
    """(N, 2) points [m] in the laser frame of the valid returns of a sensor_msgs/LaserScan
    (finite ranges within [range_min, range_max]; inf / NaN / out-of-range returns dropped)."""
    r = np.asarray(ranges, dtype=np.float64)
    angles = angle_min + angle_increment * np.arange(r.size)
    ok = np.isfinite(r) & (r >= range_min) & (r <= range_max)
    return np.stack([r[ok] * np.cos(angles[ok]), r[ok] * np.sin(angles[ok])], axis=1)


def transform_points(points, x, y, yaw):
    """Points moved by the planar transform (x, y, yaw) [m, rad] (laser frame -> map frame)."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    c, s = math.cos(yaw), math.sin(yaw)
    return np.stack([c * p[:, 0] - s * p[:, 1] + x, s * p[:, 0] + c * p[:, 1] + y], axis=1)


def distance_to_occupied(points, grid, max_distance):
    """Distance [m] of each point to the nearest occupied cell (its square; 0 inside one),
    searched up to ``max_distance``; ``inf`` where none is that close. Points outside the grid
    only see the cells inside it."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    out = np.full(len(p), np.inf)
    if len(p) == 0:
        return out
    occ = grid.occupied_mask()
    res = float(grid.resolution)
    gx = (p[:, 0] - grid.origin_x) / res  # continuous cell coordinates
    gy = (p[:, 1] - grid.origin_y) / res
    cx, cy = np.floor(gx).astype(np.int64), np.floor(gy).astype(np.int64)
    k = int(math.ceil(max_distance / res)) + 1
    for dy in range(-k, k + 1):
        for dx in range(-k, k + 1):
            ix, iy = cx + dx, cy + dy
            inside = (ix >= 0) & (iy >= 0) & (ix < grid.width) & (iy < grid.height)
            hit = np.zeros(len(p), dtype=bool)
            hit[inside] = occ[iy[inside], ix[inside]]
            if not hit.any():
                continue
            # distance from the point to the cell square [ix, ix+1] x [iy, iy+1] (cells)
            ddx = np.maximum(np.maximum(ix - gx, gx - (ix + 1)), 0.0)
            ddy = np.maximum(np.maximum(iy - gy, gy - (iy + 1)), 0.0)
            d = np.hypot(ddx, ddy) * res
            out = np.where(hit & (d < out), d, out)
    out[out > max_distance] = np.inf
    return out


def clusters(points, gap):
    """Cluster id of each point: single linkage, points closer than ``gap`` [m] are linked."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    ids = np.full(len(p), -1, dtype=np.int64)
    nxt = 0
    for start in range(len(p)):
        if ids[start] >= 0:
            continue
        ids[start] = nxt
        todo = [start]
        while todo:
            i = todo.pop()
            near = np.where((ids < 0) & (np.hypot(p[:, 0] - p[i, 0], p[:, 1] - p[i, 1]) < gap))[0]
            ids[near] = nxt
            todo.extend(near.tolist())
        nxt += 1
    return ids


def select_novel_points(
    points,
    grid,
    centre: Optional[Tuple[float, float]] = None,
    robot: Optional[Tuple[float, float]] = None,
    radius=DEFAULT_RADIUS,
    tolerance=DEFAULT_TOLERANCE,
    cluster_gap=DEFAULT_CLUSTER_GAP,
):
    """The (M, 2) map-frame points of the event's object that the map does not explain.

    ``points``: the scan in the map frame. A point is unexplained if it lies inside the grid and
    farther than ``tolerance`` [m] from every occupied cell. With ``centre`` (the event's
    object_position) the unexplained points within ``radius`` of it are kept; without one, the
    cluster (``cluster_gap``) holding the unexplained point nearest ``robot``, cut to
    ``radius`` around that point. Empty when nothing is left (or no centre and no robot)."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if len(p) == 0:
        return p
    finite = np.isfinite(p).all(axis=1)
    gx = np.floor((p[:, 0] - grid.origin_x) / grid.resolution)
    gy = np.floor((p[:, 1] - grid.origin_y) / grid.resolution)
    inside = finite & (gx >= 0) & (gy >= 0) & (gx < grid.width) & (gy < grid.height)
    p = p[inside]
    p = p[np.isinf(distance_to_occupied(p, grid, tolerance))]
    if len(p) == 0:
        return p
    if centre is not None:
        return p[np.hypot(p[:, 0] - centre[0], p[:, 1] - centre[1]) <= radius]
    if robot is None:
        return p[:0]
    first = int(np.argmin(np.hypot(p[:, 0] - robot[0], p[:, 1] - robot[1])))
    ids = clusters(p, cluster_gap)
    seed = p[first]
    p = p[ids == ids[first]]
    return p[np.hypot(p[:, 0] - seed[0], p[:, 1] - seed[1]) <= radius]
