"""2-D rasters of a World: occupancy and per-cell label ids (the sample map's PGMs)."""

import math

import numpy as np


def _cells_of(obj, res, nx, ny):
    """(ix, iy) index arrays of the cells whose square overlaps the object's footprint."""
    fp = obj.footprint()
    ix0 = max(int(math.floor(fp[:, 0].min() / res + 1e-9)), 0)
    ix1 = min(int(math.ceil(fp[:, 0].max() / res - 1e-9)), nx)
    iy0 = max(int(math.floor(fp[:, 1].min() / res + 1e-9)), 0)
    iy1 = min(int(math.ceil(fp[:, 1].max() / res - 1e-9)), ny)
    if ix1 <= ix0 or iy1 <= iy0:
        return np.zeros(0, dtype=int), np.zeros(0, dtype=int)
    ix, iy = np.meshgrid(np.arange(ix0, ix1), np.arange(iy0, iy1))
    if abs(math.sin(obj.yaw)) < 1e-9 or abs(math.cos(obj.yaw)) < 1e-9:
        return ix.ravel(), iy.ravel()  # axis-aligned: the bounding box is the footprint
    # rotated box: keep cells whose centre lies inside the footprint
    px, py = (ix + 0.5) * res - obj.center[0], (iy + 0.5) * res - obj.center[1]
    c, s = math.cos(obj.yaw), math.sin(obj.yaw)
    lx, ly = c * px + s * py, -s * px + c * py
    inside = (np.abs(lx) <= obj.size[0] / 2) & (np.abs(ly) <= obj.size[1] / 2)
    return ix[inside], iy[inside]


def rasterize(world, resolution=0.05):
    """(occupancy uint8 [ny, nx] 0/1, labels uint8 [ny, nx]) with row iy = 0 at y = 0.

    labels holds world.labels index + 1 of the last object (drawing order) covering the
    cell, 0 where none does. Every object is an obstacle of the footprint it stands on.
    """
    if resolution <= 0:
        raise ValueError("resolution must be > 0, got %r" % (resolution,))
    nx = int(round(world.size[0] / resolution))
    ny = int(round(world.size[1] / resolution))
    occ = np.zeros((ny, nx), dtype=np.uint8)
    labels = np.zeros((ny, nx), dtype=np.uint8)
    if len(world.labels) > 255:
        raise ValueError("more than 255 labels do not fit an 8-bit label image")
    for obj in world.objects:
        ix, iy = _cells_of(obj, resolution, nx, ny)
        occ[iy, ix] = 1
        labels[iy, ix] = world.labels.index(obj.label) + 1
    return occ, labels
