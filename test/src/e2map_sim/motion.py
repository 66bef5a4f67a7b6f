"""Motion of a scenario's moving actors (e2map_sim.actors): the person who steps out from
behind the partition wall and the door that swings open, both started by the robot's
approach and then driven kinematically at their speed, so that every episode with the same
robot path sees the same motion. ROS-free and MuJoCo-free: the simulator (e2map_sim.sim)
applies the state to its model after each step.
"""

import math


class PersonMotion:
    """Waits at the actor's position until the robot centre comes within activate_within of
    activate_at, then walks the path at speed [m/s] and stops at its last point."""

    def __init__(self, actor):
        self.actor = actor
        self.reset()

    def reset(self):
        """Back to the start position, not yet activated."""
        self.position = tuple(self.actor.position)
        self.active_since = None
        self._leg = 0
        self.speed = 0.0

    def update(self, t, robot_xy, dt):
        """Advances by dt [s] at time t [s] (robot centre robot_xy); returns the position."""
        a = self.actor
        if self.active_since is None:
            if math.hypot(robot_xy[0] - a.activate_at[0], robot_xy[1] - a.activate_at[1]) >= a.activate_within:
                return self.position
            self.active_since = t
        step = a.speed * dt
        x, y = self.position
        self.speed = 0.0
        while step > 1e-12 and self._leg < len(a.path):
            tx, ty = a.path[self._leg]
            d = math.hypot(tx - x, ty - y)
            if d <= step:
                x, y, step = tx, ty, step - d
                self._leg += 1
            else:
                x, y = x + (tx - x) * step / d, y + (ty - y) * step / d
                step = 0.0
            self.speed = a.speed
        self.position = (x, y)
        return self.position

    @property
    def done(self):
        """True once the person stands at the end of the path."""
        return self._leg >= len(self.actor.path)


class DoorMotion:
    """Opens the door from 0 to open_angle at speed [rad/s] once the robot centre comes
    within activate_within of activate_at; the panel geometry comes from the world's door
    object (hinge axis, footprint length and thickness)."""

    def __init__(self, actor, door_object):
        self.actor = actor
        self.door = door_object
        if door_object.hinge is None:
            raise ValueError("door actor %r: world object %r has no hinge" % (actor.name, door_object.name))
        ax, ay = door_object.hinge.axis
        cx, cy = door_object.center
        # the closed panel runs from the axis through the centre to the far edge
        self.closed_dir = math.atan2(cy - ay, cx - ax)
        self.length = 2.0 * math.hypot(cx - ax, cy - ay)
        self.half_thickness = 0.5 * min(door_object.size[0], door_object.size[1])
        self.reset()

    def reset(self):
        """Closed, not yet activated."""
        self.angle = 0.0
        self.active_since = None
        self.speed = 0.0

    def update(self, t, robot_xy, dt):
        """Advances by dt [s]; returns the hinge angle [rad]."""
        a = self.actor
        if self.active_since is None:
            if math.hypot(robot_xy[0] - a.activate_at[0], robot_xy[1] - a.activate_at[1]) >= a.activate_within:
                return self.angle
            self.active_since = t
        target = a.open_angle
        step = a.speed * dt
        before = self.angle
        self.angle = min(target, self.angle + step) if target >= 0 else max(target, self.angle - step)
        self.speed = abs(self.angle - before) / dt * self.length if dt > 0 else 0.0
        return self.angle

    def handle(self):
        """The handle's position at the current angle: on the panel at the actor's `handle`
        fraction of its length from the hinge."""
        (x0, y0), (x1, y1) = self.segment()
        f = self.actor.handle
        return x0 + f * (x1 - x0), y0 + f * (y1 - y0)

    def segment(self):
        """The panel's centre line ((x0, y0), (x1, y1)) at the current angle, map frame."""
        ax, ay = self.door.hinge.axis
        d = self.closed_dir + self.angle
        return (ax, ay), (ax + self.length * math.cos(d), ay + self.length * math.sin(d))


def nearest_on_segment(p, a, b):
    """The point of the segment a-b nearest to p."""
    ex, ey = b[0] - a[0], b[1] - a[1]
    den = ex * ex + ey * ey
    s = 0.0 if den <= 0 else max(0.0, min(1.0, ((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / den))
    return a[0] + s * ex, a[1] + s * ey
