#!/usr/bin/env python3
"""Rostest of the e2map_localization node in the MuJoCo simulator with odometry noise
(e2map_localization_ros/test/localization_sim.test, launch/sim.launch localization:=mrpt).

The node starts without an initial pose (global localization). The robot drives the room's
mapping route and back (pure pursuit on the true pose). What a user relies on: the estimate
converges within 30 s of motion, and after that, over at least 20 m, the error of ~pose to
the ground truth stays below 0.10 m and 5 degrees at the 95th percentile. With ~results_json
the figures are written for tools/bench.sh (localization_error_p95_m / _deg). Then an
/initialpose inside a wall is refused and an offset one (0.36 m, 0.15 rad) is taken: after one
turn on the spot (two at most) the estimate is back within 0.10 m and 5 degrees.
"""

import bisect
import json
import math
import sys
import threading
import time
import unittest

import rospy
import rostest
from e2map_sim import default_world_path, load_world
from e2map_sim.route import ROOM_MAPPING_ROUTE, RouteFollower
from geometry_msgs.msg import PoseWithCovarianceStamped, Twist
from nav_msgs.msg import Odometry

PKG = "e2map_localization_ros"
CONVERGED_M, CONVERGED_DEG = 0.10, 5.0
CONVERGE_WITHIN_S = 30.0
MIN_TRACKED_M = 20.0
WALL_TIMEOUT = 200.0  # s of wall clock for the route (about 40 s at the launch's 4x real time)
SPIN_WALL_TIMEOUT = 60.0  # s of wall clock for the turns after /initialpose
MAX_SPINS = 2


def _yaw(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def _percentile(values, q):
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(math.ceil(q * len(ordered))) - 1)]


def _round_trip(route, start):
    """The route, then its "go" points back to the start along the same segments."""
    points = [start] + [(s[1], s[2]) for s in route if s[0] == "go"]
    return list(route) + [("go", x, y) for x, y in reversed(points[:-1])]


class Recorder:
    """Ground truth (time-sorted) and the localizer's poses, with the driven distance."""

    def __init__(self):
        self.lock = threading.Lock()
        self.truth_t, self.truth = [], []
        self.estimates = []  # (t, x, y, yaw)
        self.distance = []  # driven distance at each truth sample

    def on_truth(self, msg):
        p = msg.pose.pose
        with self.lock:
            pose = (p.position.x, p.position.y, _yaw(p.orientation))
            step = math.hypot(pose[0] - self.truth[-1][0], pose[1] - self.truth[-1][1]) if self.truth else 0.0
            self.distance.append((self.distance[-1] if self.distance else 0.0) + step)
            self.truth_t.append(msg.header.stamp.to_sec())
            self.truth.append(pose)

    def on_pose(self, msg):
        p = msg.pose.pose
        with self.lock:
            self.estimates.append((msg.header.stamp.to_sec(), p.position.x, p.position.y, _yaw(p.orientation)))

    def errors(self):
        """(t, distance driven, position error [m], yaw error [deg]) per estimate."""
        out = []
        with self.lock:
            for t, x, y, yaw in self.estimates:
                i = bisect.bisect_left(self.truth_t, t)
                if i >= len(self.truth_t) or abs(self.truth_t[i] - t) > 0.03:
                    continue
                tx, ty, tyaw = self.truth[i]
                dyaw = math.degrees(abs(math.atan2(math.sin(yaw - tyaw), math.cos(yaw - tyaw))))
                out.append((t, self.distance[i], math.hypot(x - tx, y - ty), dyaw))
        return out


class LocalizationSimTest(unittest.TestCase):
    def setUp(self):
        self.cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=1)
        self.initial_pose = rospy.Publisher("/initialpose", PoseWithCovarianceStamped, queue_size=1, latch=True)

    def _drive(self, rec, follower, wall_deadline):
        """Follows the route on the true pose; returns the sim time the motion started."""
        motion_start = None
        rate = rospy.Rate(20.0)
        while not rospy.is_shutdown() and not follower.done():
            self.assertLess(time.time(), wall_deadline, "drive took too long (wall clock)")
            with rec.lock:
                pose = rec.truth[-1]
            v, w = follower.command(pose)
            if motion_start is None and (v or w):
                motion_start = rospy.get_rostime().to_sec()
            msg = Twist()
            msg.linear.x, msg.angular.z = v, w
            self.cmd.publish(msg)
            rate.sleep()
        self.cmd.publish(Twist())
        return motion_start

    def _send_initial_pose(self, x, y, yaw, std_xy, std_yaw):
        msg = PoseWithCovarianceStamped()
        msg.header.frame_id = "map"
        msg.header.stamp = rospy.get_rostime()
        msg.pose.pose.position.x, msg.pose.pose.position.y = x, y
        msg.pose.pose.orientation.z, msg.pose.pose.orientation.w = math.sin(0.5 * yaw), math.cos(0.5 * yaw)
        msg.pose.covariance[0] = msg.pose.covariance[7] = std_xy**2
        msg.pose.covariance[35] = std_yaw**2
        self.initial_pose.publish(msg)
        rospy.sleep(0.5)

    def _initial_pose_phase(self, rec, world):
        """A pose in a wall is refused; an offset pose is taken and the filter converges again
        within MAX_SPINS turns on the spot (one is usually enough)."""
        self._send_initial_pose(0.05, 4.0, 0.0, 0.1, 0.1)  # inside wall_left: refused
        with rec.lock:
            tx, ty, tyaw = rec.truth[-1]
        self._send_initial_pose(tx + 0.3, ty - 0.2, tyaw + 0.15, 0.3, 0.2)
        t0 = rospy.get_rostime().to_sec()
        for turn in range(MAX_SPINS):
            spin = RouteFollower([("spin", 1.0)], (tx, ty), world.robot.v_max, world.robot.w_max)
            self._drive(rec, spin, time.time() + SPIN_WALL_TIMEOUT)
            rospy.sleep(1.0)
            after = [e for e in rec.errors() if e[0] > t0]
            self.assertGreater(len(after), 5, "no estimates after /initialpose")
            last = after[-1]
            rospy.loginfo("after /initialpose and %d turn(s): %.3f m, %.2f deg", turn + 1, last[2], last[3])
            if last[2] < CONVERGED_M and last[3] < CONVERGED_DEG:
                return
        self.fail("after /initialpose and %d turns: %.3f m, %.2f deg" % (MAX_SPINS, last[2], last[3]))

    def test_global_localization_then_tracking_with_odometry_noise(self):
        rec = Recorder()
        rospy.Subscriber("/ground_truth/odom", Odometry, rec.on_truth, queue_size=200)
        rospy.Subscriber("/e2map_localization/pose", PoseWithCovarianceStamped, rec.on_pose, queue_size=50)
        world = load_world(default_world_path())
        start = tuple(world.robot.start[:2])
        follower = RouteFollower(_round_trip(ROOM_MAPPING_ROUTE, start), start, world.robot.v_max, world.robot.w_max)
        wall0 = time.time()
        while not rospy.is_shutdown() and not rec.truth:
            if time.time() - wall0 > 90.0:
                self.fail("no /ground_truth/odom from the simulator within 90 s")
            time.sleep(0.05)
        motion_start = self._drive(rec, follower, time.time() + WALL_TIMEOUT)

        errors = rec.errors()
        self.assertGreater(len(errors), 100, "too few ~pose estimates")
        # Converged: the first estimate from which the error stays inside the bounds for 3 s.
        converged_at = None
        for k, (t, _, _, _) in enumerate(errors):
            window = [x for x in errors[k:] if x[0] <= t + 3.0]
            if all(x[2] < CONVERGED_M and x[3] < CONVERGED_DEG for x in window):
                converged_at = k
                break
        self.assertIsNotNone(converged_at, "global localization never converged")
        t_conv = errors[converged_at][0] - motion_start
        tracked = errors[converged_at:]
        driven = tracked[-1][1] - tracked[0][1]
        p95_m = _percentile([x[2] for x in tracked], 0.95)
        p95_deg = _percentile([x[3] for x in tracked], 0.95)
        rospy.loginfo(
            "converged after %.1f s of motion; tracked %.1f m, %d estimates: error p95 %.3f m, %.2f deg",
            t_conv,
            driven,
            len(tracked),
            p95_m,
            p95_deg,
        )
        results = rospy.get_param("~results_json", "")
        if results:
            with open(results, "w", encoding="utf-8") as f:
                json.dump(
                    {
                        "localization_error_p95_m": round(p95_m, 4),
                        "localization_error_p95_deg": round(p95_deg, 3),
                        "localization_converge_s": round(t_conv, 2),
                        "localization_tracked_m": round(driven, 2),
                    },
                    f,
                )
        self.assertLess(t_conv, CONVERGE_WITHIN_S, "global localization took %.1f s of motion" % t_conv)
        self.assertGreaterEqual(driven, MIN_TRACKED_M)
        self.assertLess(p95_m, 0.10)
        self.assertLess(p95_deg, 5.0)
        self._initial_pose_phase(rec, world)


if __name__ == "__main__":
    rospy.init_node("rostest_localization_sim")
    rostest.rosrun(PKG, "rostest_localization_sim", LocalizationSimTest, sys.argv)
