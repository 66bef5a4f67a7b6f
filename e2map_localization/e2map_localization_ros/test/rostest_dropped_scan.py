#!/usr/bin/env python3
"""Rostest of the e2map_localization node's dropped-scan warning
(e2map_localization_ros/test/localization_dropped_scan.test), on wall time without a simulator.

What a user relies on when the laser and odometry clocks disagree: scans stamped 2 s after the
newest odom -> base_link overflow the message filter's queue and are dropped with a warning
that names the lag (+2 s, "the scan is newer than the odometry"); scans older than the tf cache
are dropped as such; and neither moves the estimate (no ~pose is published for them).
"""

import re
import threading
import time
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import PoseWithCovarianceStamped, TransformStamped
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import LaserScan

PKG = "e2map_localization_ros"
NODE = "/e2map_localization"


def _transform(parent, child, stamp):
    t = TransformStamped()
    t.header.frame_id, t.child_frame_id, t.header.stamp = parent, child, stamp
    t.transform.translation.x, t.transform.translation.y = 1.0, 1.5
    t.transform.rotation.w = 1.0
    return t


def _scan(stamp):
    s = LaserScan()
    s.header.frame_id, s.header.stamp = "laser", stamp
    s.angle_min, s.angle_increment = -3.14159, 2 * 3.14159 / 360
    s.angle_max = s.angle_min + 359 * s.angle_increment
    s.range_min, s.range_max = 0.05, 10.0
    s.ranges = [2.0] * 360
    return s


class DroppedScanTest(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.warnings, self.poses = [], []
        rospy.Subscriber("/rosout", Log, self._on_log, queue_size=100)
        rospy.Subscriber(NODE + "/pose", PoseWithCovarianceStamped, self._on_pose, queue_size=10)
        self.tf = tf2_ros.TransformBroadcaster()
        self.static_tf = tf2_ros.StaticTransformBroadcaster()
        self.scans = rospy.Publisher("/scan", LaserScan, queue_size=50)
        self.static_tf.sendTransform(_transform("base_link", "laser", rospy.Time(0)))
        deadline = time.time() + 30.0
        while self.scans.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.1)
        self.assertGreater(self.scans.get_num_connections(), 0, "the node does not subscribe /scan")

    def _on_log(self, msg):
        if msg.name == NODE and msg.level == Log.WARN and "dropped" in msg.msg:
            with self.lock:
                self.warnings.append(msg.msg)

    def _on_pose(self, msg):
        with self.lock:
            self.poses.append(msg)

    def _send_odom(self, stamp):
        """odom -> base_link at `stamp`, repeated for 0.5 s (the first may precede the connection)."""
        for _ in range(10):
            self.tf.sendTransform(_transform("odom", "base_link", stamp))
            time.sleep(0.05)

    def _wait_warning(self, pattern, timeout=10.0):
        deadline = time.time() + timeout
        while time.time() < deadline:
            with self.lock:
                hits = [w for w in self.warnings if re.search(pattern, w)]
            if hits:
                return hits[0]
            time.sleep(0.1)
        with self.lock:
            self.fail("no warning matching %r; warnings: %s" % (pattern, self.warnings))

    def test_scans_ahead_of_odometry_and_too_old_are_dropped_with_the_lag(self):
        odom_stamp = rospy.Time.now()
        self._send_odom(odom_stamp)
        for _ in range(30):  # the queue holds 20: the oldest are dropped
            self.scans.publish(_scan(odom_stamp + rospy.Duration(2.0)))
            time.sleep(0.01)
        text = self._wait_warning(r"dropped")
        lag = float(re.search(r"\): ([+-][0-9.]+) s from the newest", text).group(1))
        self.assertAlmostEqual(lag, 2.0, delta=0.05, msg=text)
        self.assertIn("newer than the odometry", text)
        with self.lock:
            self.assertEqual(self.poses, [], "a dropped scan updated the filter")
        time.sleep(5.5)  # the warning is throttled to one per 5 s
        self._send_odom(rospy.Time.now())
        for _ in range(3):
            self.scans.publish(_scan(rospy.Time.now() - rospy.Duration(60.0)))
            time.sleep(0.05)
        text = self._wait_warning(r"older than the tf cache")
        self.assertIn("dropped", text)


if __name__ == "__main__":
    rospy.init_node("rostest_dropped_scan")
    rostest.rosrun(PKG, "rostest_dropped_scan", DroppedScanTest)
