"""Scripted routes for the simulated base: pure pursuit on the true pose, in-place spins.

ROS-free. A route is a list of steps: ("go", x, y) drives to (x, y) along the straight line
from the previous point, ("spin", turns) turns on the spot (counter-clockwise).
"""

import math

# The mapping route of config/worlds/room.yaml: free-space waypoints at least 0.35 m from
# every obstacle, with spins where the camera should sweep the whole room.
ROOM_MAPPING_ROUTE = [
    ("spin", 1.0),
    ("go", 4.5, 1.3),
    ("go", 6.7, 1.5),
    ("spin", 1.0),
    ("go", 6.7, 4.5),
    ("go", 6.5, 6.5),
    ("spin", 1.0),
    ("go", 4.5, 6.6),
    ("go", 4.5, 2.4),
    ("spin", 1.0),
    ("go", 2.0, 2.2),
    ("go", 1.2, 4.5),
    ("spin", 1.0),
    ("go", 3.2, 5.6),
    ("spin", 1.0),
]


def _wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


class RouteFollower:
    """Turns a route into (v, w) commands from the true pose; done() once the last step ends."""

    def __init__(self, route, start, v_max, w_max, lookahead=0.5, tolerance=0.15):
        """start: (x, y) the first "go" starts from; limits in m/s and rad/s."""
        self.route = list(route)
        self.v_max, self.w_max = v_max, w_max
        self.lookahead, self.tolerance = lookahead, tolerance
        self.index = 0
        self._from = (float(start[0]), float(start[1]))
        self._spun = None
        self._last_yaw = None

    def done(self):
        """True once every step is finished."""
        return self.index >= len(self.route)

    def command(self, pose):
        """(v, w) for the pose (x, y, yaw); (0, 0) when the route is done."""
        while not self.done():
            step = self.route[self.index]
            cmd = self._spin(step[1], pose) if step[0] == "spin" else self._go(step[1], step[2], pose)
            if cmd is not None:
                return cmd
            self.index += 1
        return 0.0, 0.0

    def _spin(self, turns, pose):
        if self._spun is None:
            self._spun, self._last_yaw = 0.0, pose[2]
        self._spun += _wrap(pose[2] - self._last_yaw)
        self._last_yaw = pose[2]
        left = 2.0 * math.pi * turns - self._spun
        if left <= 0.05:
            self._spun = None
            return None
        return 0.0, min(self.w_max, max(0.3, 2.0 * left))

    def _go(self, x, y, pose):
        px, py, yaw = pose
        dist = math.hypot(x - px, y - py)
        if dist < self.tolerance:
            self._from = (x, y)
            return None
        # carrot: the point lookahead ahead of the pose's projection on the segment
        fx, fy = self._from
        sx, sy = x - fx, y - fy
        seg = math.hypot(sx, sy)
        if seg > 1e-9 and dist > self.lookahead:
            u = max(0.0, min(1.0, ((px - fx) * sx + (py - fy) * sy) / (seg * seg)))
            s = min(seg, u * seg + self.lookahead)
            cx, cy = fx + sx * s / seg, fy + sy * s / seg
        else:
            cx, cy = x, y
        alpha = _wrap(math.atan2(cy - py, cx - px) - yaw)
        if abs(alpha) > 0.6:  # turn on the spot first
            return 0.0, math.copysign(min(self.w_max, max(0.3, 2.5 * abs(alpha))), alpha)
        v = self.v_max * min(1.0, dist / 0.4) * (1.0 - 0.5 * abs(alpha) / 0.6)
        ld = max(math.hypot(cx - px, cy - py), 1e-6)
        w = max(-self.w_max, min(self.w_max, 2.0 * v * math.sin(alpha) / ld + 1.0 * alpha))
        return v, w
