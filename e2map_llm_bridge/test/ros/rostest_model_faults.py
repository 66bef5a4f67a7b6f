#!/usr/bin/env python3
"""rostest: a misbehaving model server neither stops navigation nor changes the map.

A local OpenAI-compatible server (libtest_mock_server, port 18931) answers the reflection
node's roles with HTTP 500, HTTP 429, a hang past the 1 s timeout, and text without JSON,
one kind per event, while e2map_navigation drives the kinematic base to a goal. Every event
must get a Reflection with map_updated false saying the reflection failed, be journaled with
the event and its failure code, the goal must be SUCCEEDED, and e2map_server's cost map must
be what it was (no update window published).
"""

import json
import math
import os
import sys
import time
import unittest

import actionlib
import numpy as np
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from e2map_llm_bridge_ros.msg_convert import pose_stamped, rgb_to_image
from e2map_msgs.msg import Event, Reflection
from map_msgs.msg import OccupancyGridUpdate
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import OccupancyGrid
from sensor_msgs.msg import Image

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from libtest_mock_server import MockChatServer

FAULTS = [
    ("http_500", [("status", 500)], "backend"),
    ("http_429", [("status", 429, "0")], "backend"),
    ("hang", [("sleep", 3.0, "too late")], "timeout"),
    ("no_json", [("text", "I bumped into something.")], "bad_answer"),
]


def make_event(kind, x, y):
    ev = Event()
    ev.header.stamp = rospy.Time.now()
    ev.header.frame_id = "map"
    ev.robot_pose = pose_stamped(x, y, 0.0, frame_id="map", stamp=ev.header.stamp)
    ev.event_type = kind
    ev.object = "chair"
    ev.object_position.x = float("nan")
    ev.object_position.y = float("nan")
    ev.distance = 0.02
    ev.robot_speed = 0.4
    ev.source = "rostest"
    return ev


class ModelFaultsCheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("model_faults_check")
        cls.model = MockChatServer([("status", 500)], port=18931).__enter__()
        cls.reflections, cls.updates = [], []
        rospy.Subscriber("/e2map/reflection", Reflection, cls.reflections.append)
        rospy.Subscriber("/e2map_server/cost_map_updates", OccupancyGridUpdate, cls.updates.append)
        cls.events = rospy.Publisher("/e2map/event", Event, queue_size=5)
        cls.camera = rospy.Publisher("/camera/rgb/image_raw", Image, queue_size=5)
        frame = np.full((6, 8, 3), 120, np.uint8)
        cls.camera_timer = rospy.Timer(
            rospy.Duration(0.05), lambda _e: cls.camera.publish(rgb_to_image(frame, stamp=rospy.Time.now()))
        )
        cls.client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        if not cls.client.wait_for_server(rospy.Duration(60.0)):
            raise RuntimeError("no move_base action server")
        deadline = time.monotonic() + 20.0
        while cls.events.get_num_connections() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        cls.journal = rospy.get_param("/reflection/journal")
        if os.path.exists(cls.journal):
            os.remove(cls.journal)

    @classmethod
    def tearDownClass(cls):
        cls.model.__exit__(None, None, None)

    def wait_reflections(self, n, timeout=30.0):
        deadline = time.monotonic() + timeout
        while len(self.reflections) < n and time.monotonic() < deadline:
            time.sleep(0.05)
        self.assertGreaterEqual(len(self.reflections), n)

    def test_navigation_goes_on_and_the_map_is_unchanged(self):
        before = rospy.wait_for_message("/e2map_server/cost_map", OccupancyGrid, timeout=30.0)
        goal = MoveBaseGoal()
        goal.target_pose.header.frame_id = "map"
        goal.target_pose.pose.position.x, goal.target_pose.pose.position.y = 3.0, 1.5
        goal.target_pose.pose.orientation.w = 1.0
        self.client.send_goal(goal)
        for k, (_kind, script, _code) in enumerate(FAULTS):
            self.model.replies = list(script)
            self.events.publish(make_event("collision", 1.0 + 0.3 * k, 1.5))
            self.wait_reflections(k + 1)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(90.0)))
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED, self.client.get_goal_status_text())
        for r, (kind, _script, _code) in zip(self.reflections, FAULTS):
            self.assertFalse(r.map_updated, kind)
            self.assertIn("reflection failed", r.message, kind)
        with open(self.journal) as f:
            records = [json.loads(line) for line in f if line.strip()]
        self.assertEqual([r["failure"] for r in records], [code for _k, _s, code in FAULTS])
        for r in records:
            self.assertFalse(r["map_updated"])
            self.assertEqual(r["event"]["event_type"], "collision")
            self.assertTrue(math.isfinite(r["event"]["robot_pose"]["x"]))
        after = rospy.wait_for_message("/e2map_server/cost_map", OccupancyGrid, timeout=10.0)
        self.assertEqual(list(after.data), list(before.data))
        self.assertEqual(self.updates, [])
        self.assertGreaterEqual(len(self.model.requests), 2 * len(FAULTS))  # retried


if __name__ == "__main__":
    rostest.rosrun("e2map_llm_bridge", "model_faults", ModelFaultsCheck, sys.argv)
