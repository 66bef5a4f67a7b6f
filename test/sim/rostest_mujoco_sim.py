#!/usr/bin/env python3
"""Rostest of the MuJoCo simulator node (test/nodes/mujoco_sim.py, launched by
test/sim/mujoco_sim.test through launch/sim.launch with use_sim_time).

What a user of the simulator relies on: the node is the clock (/clock advances), the base's
topics arrive, a /cmd_vel command moves the robot as commanded, ~reset brings it back to the
start pose, and the camera topics (rgb8, 32FC1 metres, 16UC1 ids) arrive with one stamp
per camera tick once someone subscribes.
"""

import math
import sys
import threading
import unittest

import rospy
import rostest
from e2map_msgs.msg import SegmentationLabels
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Image, LaserScan
from std_srvs.srv import Trigger

PKG = "e2map_tests"
START = (1.0, 1.5)
WALL_TIMEOUT = 30.0


class Latest:
    """The last message of a topic, and a count."""

    def __init__(self, topic, cls):
        self.msg, self.count = None, 0
        self.lock = threading.Lock()
        self.sub = rospy.Subscriber(topic, cls, self.on_msg, queue_size=20)

    def on_msg(self, msg):
        with self.lock:
            self.msg, self.count = msg, self.count + 1


class MujocoSimTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_mujoco_sim")
        cls.truth = Latest("/ground_truth/odom", Odometry)
        cls.cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=1)
        rospy.wait_for_service("/mujoco_sim/reset", WALL_TIMEOUT)
        cls.reset = rospy.ServiceProxy("/mujoco_sim/reset", Trigger)
        rospy.wait_for_message("/clock", Clock, WALL_TIMEOUT)

    def setUp(self):
        self.assertTrue(self.reset().success)
        rospy.sleep(0.2)

    def test_clock_advances(self):
        a = rospy.wait_for_message("/clock", Clock, WALL_TIMEOUT).clock
        rospy.sleep(0.5)  # sim time
        b = rospy.wait_for_message("/clock", Clock, WALL_TIMEOUT).clock
        self.assertGreaterEqual((b - a).to_sec(), 0.5)

    def test_scan_and_odom_arrive(self):
        scan = rospy.wait_for_message("/scan", LaserScan, WALL_TIMEOUT)
        self.assertEqual(len(scan.ranges), 360)
        self.assertEqual(scan.header.frame_id, "laser")
        # ahead of the start pose: the right wall's face at x = 7.9
        ahead = scan.ranges[int(round((0.0 - scan.angle_min) / scan.angle_increment))]
        self.assertAlmostEqual(ahead, 7.9 - START[0], delta=0.05)
        odom = rospy.wait_for_message("/odom", Odometry, WALL_TIMEOUT)
        self.assertEqual((odom.header.frame_id, odom.child_frame_id), ("odom", "base_link"))

    def _drive(self, v, w, duration):
        end = rospy.Time.now() + rospy.Duration(duration)
        twist = Twist()
        twist.linear.x, twist.angular.z = v, w
        while rospy.Time.now() < end and not rospy.is_shutdown():
            self.cmd.publish(twist)
            rospy.sleep(0.05)
        self.cmd.publish(Twist())
        rospy.sleep(1.0)  # decelerate and stop

    def test_cmd_vel_moves_the_robot_and_reset_restores_the_start(self):
        self._drive(0.3, 0.0, 3.0)
        p = self.truth.msg.pose.pose.position
        # 3 s at 0.3 m/s plus the ramps at 1 m/s^2 (0.3 s each way), within tolerance
        self.assertAlmostEqual(p.x - START[0], 0.3 * 3.0, delta=0.15)
        self.assertAlmostEqual(p.y, START[1], delta=0.02)
        self.assertTrue(self.reset().success)
        rospy.sleep(0.2)
        p = self.truth.msg.pose.pose.position
        self.assertAlmostEqual(p.x, START[0], delta=1e-3)
        self.assertAlmostEqual(p.y, START[1], delta=1e-3)

    def test_camera_topics_arrive_when_subscribed(self):
        rgb = Latest("/camera/rgb/image_raw", Image)
        depth = Latest("/camera/depth/image_raw", Image)
        seg = Latest("/camera/segmentation/image_raw", Image)
        deadline = rospy.Time.now() + rospy.Duration(10.0)
        while min(rgb.count, depth.count, seg.count) < 2 and rospy.Time.now() < deadline:
            rospy.sleep(0.1)
        self.assertGreaterEqual(min(rgb.count, depth.count, seg.count), 2)
        self.assertEqual((rgb.msg.encoding, depth.msg.encoding, seg.msg.encoding), ("rgb8", "32FC1", "16UC1"))
        self.assertEqual((rgb.msg.width, rgb.msg.height), (160, 120))
        self.assertEqual(depth.msg.header.frame_id, "camera_optical_frame")
        labels = rospy.wait_for_message("/camera/segmentation/labels", SegmentationLabels, WALL_TIMEOUT)
        self.assertIn("chair", labels.labels)
        self.assertFalse(math.isnan(rgb.msg.header.stamp.to_sec()))


if __name__ == "__main__":
    rostest.rosrun(PKG, "rostest_mujoco_sim", MujocoSimTest, sys.argv)
