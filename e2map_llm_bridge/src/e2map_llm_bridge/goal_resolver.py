"""Goal APIs: goal calls + grounded objects -> goal poses on the map.

Conventions (map axes, as in the authors' code; not robot-relative)::

                 +y  (top)
                  ^
        go_top_of |   goal = margin above the object's highest cell
                  |
   go_left_of  [object]  go_right_of   -> +x (right)
   (-x side)      |       (+x side)
                  |
       go_bottom_of   goal = margin below the object's lowest cell ("in front of")

* ``go_left_of`` / ``go_right_of`` / ``go_top_of`` / ``go_bottom_of``: the ideal point is
  ``margin`` beyond the object's extreme cell edge in that direction, level with the
  object's centroid on the other axis; the goal is the free cell with clearance nearest
  to it that lies beyond the extreme point (within ``search_radius``; ties: lower iy,
  then lower ix).
* ``go_to``: among the free cells with clearance, those nearest to the object (within
  one cell of the minimum distance); of those, the one nearest to the previous goal
  (or the start).
* ``go_between``: the midpoint of the closest pair of cells of the two objects; if that
  cell is not free with clearance, the nearest one that is (within ``search_radius``).

A free cell "with clearance" is a free cell (unknown ones too if ``unknown_is_free``)
whose distance to the nearest obstacle / unknown / off-map cell is at least
``clearance``. The goal's yaw faces the object (go_between: perpendicular to the pair).
"""

import math
from dataclasses import dataclass, field
from typing import List

import numpy as np

from .config import GoalSettings
from .errors import GoalError, GroundingError
from .goal_program import GOAL_APIS
from .grounding import Cluster, Grounder


def _beyond(axis, sign, edge):
    """Cell filter for the directional goals: True where the cell's coordinate on ``axis``
    (0 = x, 1 = y) lies beyond ``edge`` in the direction ``sign`` (+1 or -1)."""

    def side(xs, ys):
        coord = xs if axis == 0 else ys
        return sign * (coord - edge) > 0

    return side


@dataclass
class Goal:
    """One goal of a plan."""

    api: str  #: the goal API called
    objects: List[str]  #: object words as in the plan
    x: float  #: goal position, map frame [m]
    y: float
    yaw: float  #: heading at the goal [rad] (faces the object)
    clusters: List[Cluster] = field(default_factory=list)  #: the grounded objects

    @property
    def object_centroids(self):
        return [c.centroid for c in self.clusters]

    def to_dict(self):
        return {
            "api": self.api,
            "objects": list(self.objects),
            "x": round(self.x, 4),
            "y": round(self.y, 4),
            "yaw": round(self.yaw, 4),
            "object_centroids": [[round(c[0], 4), round(c[1], 4)] for c in self.object_centroids],
            "labels": [c.label for c in self.clusters],
            "similarities": [round(float(c.similarity), 4) for c in self.clusters],
        }


class GoalResolver(object):
    """``GoalResolver(e2map, encoder=..., goal_settings, grounding_settings).resolve(plan, start_xy)``."""

    def __init__(self, e2map, encoder=None, goal_settings=None, grounding_settings=None, grounder=None):
        self.map = e2map
        self.goal_settings = goal_settings if goal_settings is not None else GoalSettings()
        self.goal_settings.validate()
        if grounder is None:
            if encoder is None:
                raise GroundingError("GoalResolver needs an encoder or a grounder")
            grounder = Grounder(e2map, encoder, grounding_settings)
        self.grounder = grounder
        self._free = None

    # ---- free space -----------------------------------------------------------------
    def free_with_clearance(self):
        """bool [H, W]: cells a goal may be placed on (cached)."""
        if self._free is None:
            import cv2

            m, g = self.map, self.goal_settings
            free = m.free_mask(g.unknown_is_free)
            padded = np.zeros((m.height + 2, m.width + 2), dtype=np.uint8)
            padded[1:-1, 1:-1] = free.astype(np.uint8)
            dist = cv2.distanceTransform(padded, cv2.DIST_L2, cv2.DIST_MASK_PRECISE)[1:-1, 1:-1]
            # distanceTransform gives the distance from a free cell centre to the nearest
            # blocked cell centre; the clearance is measured to that cell's edge.
            self._free = free & ((dist - 0.5) * m.resolution >= g.clearance - 1e-9)
        return self._free

    def _cell_xy(self, cells):
        m = self.map
        return m.cell_center(cells % m.width, cells // m.width)

    def _nearest_free(self, x, y, what, side=None):
        """Nearest free-with-clearance cell to (x, y) within search_radius; ``side`` is
        an optional predicate on candidate (xs, ys) arrays."""
        m, g = self.map, self.goal_settings
        free = self.free_with_clearance()
        r = int(math.ceil(g.search_radius / m.resolution)) + 1
        cx, cy = m.world_to_cell(x, y)
        x0, x1 = max(0, cx - r), min(m.width, cx + r + 1)
        y0, y1 = max(0, cy - r), min(m.height, cy + r + 1)
        if x0 >= x1 or y0 >= y1:
            raise GoalError("%s: the ideal goal point (%.2f, %.2f) is off the map" % (what, x, y))
        iy, ix = np.nonzero(free[y0:y1, x0:x1])
        ix, iy = ix + x0, iy + y0
        xs, ys = m.cell_center(ix, iy)
        d2 = (xs - x) ** 2 + (ys - y) ** 2
        ok = d2 <= (g.search_radius + 1e-9) ** 2
        if side is not None:
            ok &= side(xs, ys)
        if not np.any(ok):
            raise GoalError(
                "%s: no free cell with %.2f m clearance within %.2f m of (%.2f, %.2f)"
                % (what, g.clearance, g.search_radius, x, y)
            )
        idx = np.flatnonzero(ok)
        # ties (equal distance up to rounding): lower iy, then lower ix
        k = idx[np.lexsort((ix[idx], iy[idx], np.round(d2[idx], 9)))[0]]
        return float(xs[k]), float(ys[k])

    # ---- the six APIs ---------------------------------------------------------------
    def _directional(self, api, obj, cluster):
        m, g = self.map, self.goal_settings
        xs, ys = self._cell_xy(cluster.cells)
        half = m.resolution / 2.0
        cx, cy = cluster.centroid
        what = "%s(%r)" % (api, obj)
        if api == "go_left_of":
            edge = float(xs.min()) - half
            gx, gy = edge - g.margin, cy
            side = _beyond(0, -1.0, edge)
        elif api == "go_right_of":
            edge = float(xs.max()) + half
            gx, gy = edge + g.margin, cy
            side = _beyond(0, 1.0, edge)
        elif api == "go_top_of":
            edge = float(ys.max()) + half
            gx, gy = cx, edge + g.margin
            side = _beyond(1, 1.0, edge)
        else:  # go_bottom_of
            edge = float(ys.min()) - half
            gx, gy = cx, edge - g.margin
            side = _beyond(1, -1.0, edge)
        x, y = self._nearest_free(gx, gy, what, side)
        return x, y, math.atan2(cy - y, cx - x)

    def _go_to(self, obj, cluster, from_xy):
        import cv2

        m = self.map
        free = self.free_with_clearance()
        if not free.any():
            raise GoalError("go_to(%r): the map has no free cell with clearance" % obj)
        # exact Euclidean distance (cell centres) from every cell to the object's nearest cell
        not_obj = np.ones(m.width * m.height, dtype=np.uint8)
        not_obj[cluster.cells] = 0
        dist = cv2.distanceTransform(not_obj.reshape(m.height, m.width), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
        fy, fx = np.nonzero(free)
        best = dist[fy, fx].astype(np.float64) * m.resolution
        dmin = float(best.min())
        if dmin > self.goal_settings.search_radius + self.goal_settings.clearance + m.resolution:
            raise GoalError(
                "go_to(%r): no free cell with clearance within %.2f m of the object"
                % (obj, self.goal_settings.search_radius)
            )
        ring = np.flatnonzero(best <= dmin + m.resolution + 1e-6)
        fxs, fys = m.cell_center(fx[ring], fy[ring])
        ref = from_xy if from_xy is not None else (m.origin[0], m.origin[1])
        d2 = np.round((fxs - ref[0]) ** 2 + (fys - ref[1]) ** 2, 9)
        k = int(np.lexsort((fx[ring], fy[ring], np.round(best[ring], 6), d2))[0])
        x, y = float(fxs[k]), float(fys[k])
        # face the object's nearest cell
        oxs, oys = self._cell_xy(cluster.cells)
        j = int(np.argmin((oxs - x) ** 2 + (oys - y) ** 2))
        return x, y, math.atan2(float(oys[j]) - y, float(oxs[j]) - x)

    def _go_between(self, a, b, ca, cb):
        if np.intersect1d(ca.cells, cb.cells).size:
            raise GoalError("go_between(%r, %r): both words grounded to the same cells" % (a, b))
        axs, ays = self._cell_xy(ca.cells)
        bxs, bys = self._cell_xy(cb.cells)
        best = (np.inf, 0, 0)
        for s in range(0, axs.size, 2048):
            dx = axs[s : s + 2048, None] - bxs[None, :]
            dy = ays[s : s + 2048, None] - bys[None, :]
            d = dx * dx + dy * dy
            k = int(np.argmin(d))
            i, j = divmod(k, d.shape[1])
            if d[i, j] < best[0]:
                best = (float(d[i, j]), s + i, j)
        _, i, j = best
        mx, my = (axs[i] + bxs[j]) / 2.0, (ays[i] + bys[j]) / 2.0
        x, y = self._nearest_free(float(mx), float(my), "go_between(%r, %r)" % (a, b))
        yaw = math.atan2(float(bys[j] - ays[i]), float(bxs[j] - axs[i])) + math.pi / 2.0
        return x, y, math.atan2(math.sin(yaw), math.cos(yaw))

    def resolve_call(self, api, objects, from_xy=None):
        """One goal call -> Goal (raises GroundingError / GoalError)."""
        if api not in GOAL_APIS or len(objects) != GOAL_APIS[api]:
            raise GoalError("unknown goal API call %s(%s)" % (api, ", ".join(map(repr, objects))))
        clusters = [self.grounder.ground(o, near_xy=from_xy) for o in objects]
        if api == "go_to":
            x, y, yaw = self._go_to(objects[0], clusters[0], from_xy)
        elif api == "go_between":
            x, y, yaw = self._go_between(objects[0], objects[1], clusters[0], clusters[1])
        else:
            x, y, yaw = self._directional(api, objects[0], clusters[0])
        return Goal(api=api, objects=list(objects), x=x, y=y, yaw=yaw, clusters=clusters)

    def resolve(self, plan, start_xy=None):
        """Goals of a plan (Plan or list of (api, [objects])) in order; each go_to is
        resolved from the previous goal (the first from ``start_xy``)."""
        calls = plan.calls if hasattr(plan, "calls") else plan
        goals = []
        here = start_xy
        for api, objects in calls:
            g = self.resolve_call(api, list(objects), from_xy=here)
            goals.append(g)
            here = (g.x, g.y)
        return goals
