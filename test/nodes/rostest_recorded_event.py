#!/usr/bin/env python3
"""Rostest node of test/bag_recorded_event.test: a simulator-recorded event bag replayed into
the reflection loop. Expects one e2map_msgs/Reflection of the bag's event with the map
updated, and E(x) (e2map_server/get_emotion) raised somewhere on the segment from the object
involved to the robot at the event, lowered nowhere on it."""

import math
import sys
import time
import unittest

import rosbag
import rospy
import rostest
from e2map_msgs.msg import Event, Reflection
from e2map_msgs.srv import GetEmotion
from geometry_msgs.msg import PointStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import LaserScan
from tf2_msgs.msg import TFMessage

N_PROBES = 9


def _point(x, y):
    p = PointStamped()
    p.header.frame_id = "map"
    p.point.x, p.point.y = x, y
    return p


class RecordedEventTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_recorded_event")
        with rosbag.Bag(rospy.get_param("~bag")) as bag:
            cls.bagged = [m for _, m, _ in bag.read_messages(topics=["/e2map/event"])]
            cls.bag_end = bag.get_end_time()
        ev = cls.bagged[0]
        rx, ry = ev.robot_pose.pose.position.x, ev.robot_pose.pose.position.y
        ox, oy = ev.object_position.x, ev.object_position.y
        cls.probes = [
            (ox + (rx - ox) * k / (N_PROBES - 1), oy + (ry - oy) * k / (N_PROBES - 1)) for k in range(N_PROBES)
        ]
        rospy.wait_for_service("/e2map_server/get_emotion", timeout=40.0)
        cls.get_emotion = rospy.ServiceProxy("/e2map_server/get_emotion", GetEmotion)
        cls.before = [cls.get_emotion(point=_point(*p)) for p in cls.probes]
        cls.reflections, cls.events = [], []
        rospy.Subscriber("/e2map/reflection", Reflection, cls.reflections.append)
        # every bagged topic needs a subscriber before rosbag play --wait-for-subscribers starts
        cls._subs = [
            rospy.Subscriber(t, c, lambda _m: None)
            for t, c in (("/scan", LaserScan), ("/odom", Odometry), ("/tf", TFMessage), ("/tf_static", TFMessage))
        ]
        rospy.Subscriber("/e2map/event", Event, cls.events.append)
        deadline = time.monotonic() + 60.0
        while time.monotonic() < deadline and (rospy.get_time() < cls.bag_end - 0.1 or not cls.reflections):
            time.sleep(0.1)
        time.sleep(1.0)
        cls.after = [cls.get_emotion(point=_point(*p)) for p in cls.probes]

    def test_one_reflection_updated_the_map(self):
        self.assertEqual(len(self.bagged), 1)
        self.assertEqual(len(self.events), 1, "the bag's event was not replayed")
        self.assertEqual(len(self.reflections), 1, [r.message for r in self.reflections])
        r = self.reflections[0]
        self.assertEqual(r.event.event_type, self.bagged[0].event_type)
        self.assertEqual(r.event.object, self.bagged[0].object)
        self.assertTrue(r.map_updated, r.message)
        self.assertGreater(r.cells_updated, 0)
        self.assertTrue(r.description)

    def test_emotion_rises_between_the_object_and_the_robot(self):
        for b, a in zip(self.before, self.after):
            self.assertTrue(b.success and a.success, (b.message, a.message))
        rises = [a.emotion - b.emotion for b, a in zip(self.before, self.after)]
        self.assertTrue(all(r >= -1e-9 for r in rises), rises)
        self.assertTrue(any(r > 0 for r in rises), rises)
        self.assertTrue(any(a.cost > b.cost for b, a in zip(self.before, self.after)))
        self.assertTrue(all(math.isfinite(a.emotion) for a in self.after))


if __name__ == "__main__":
    rostest.rosrun("e2map_tests", "recorded_event", RecordedEventTest, sys.argv)
