#!/usr/bin/env python3
"""rostest: goal_selector + instruction + reflection (launch/llm_bridge.launch) with a real
e2map_server and a fake move_base that holds the first goal until an event has been
handled. Checks the event sequence end to end: stop (goal cancelled), reflection (map
updated on the server), resume of the same goal, then the next goal, episode succeeded.
"""

import json
import threading
import time
import unittest

import actionlib
import numpy as np
import rospy
import rostest
from e2map_llm_bridge_ros.msg_convert import pose_stamped, rgb_to_image
from e2map_msgs.msg import Event, Reflection
from e2map_msgs.srv import GetEmotion, SelectGoals
from geometry_msgs.msg import PointStamped
from move_base_msgs.msg import MoveBaseAction, MoveBaseResult
from sensor_msgs.msg import Image
from std_msgs.msg import String


class FakeMoveBase:
    def __init__(self):
        self.goals = []
        self.outcomes = []
        self.hold_first = True
        self.server = actionlib.SimpleActionServer("move_base", MoveBaseAction, self.execute, auto_start=False)
        self.server.start()

    def execute(self, goal):
        p = goal.target_pose.pose.position
        self.goals.append((round(p.x, 4), round(p.y, 4)))
        hold = self.hold_first and len(self.goals) == 1
        end = time.monotonic() + (30.0 if hold else 0.2)
        while time.monotonic() < end and not rospy.is_shutdown():
            if self.server.is_preempt_requested():
                self.outcomes.append("preempted")
                self.server.set_preempted()
                return
            time.sleep(0.01)
        self.outcomes.append("succeeded")
        self.server.set_succeeded(MoveBaseResult())


class TestBridgeLoop(unittest.TestCase):
    def test_event_stop_reflect_resume(self):
        rospy.init_node("rostest_loop")
        mb = FakeMoveBase()
        statuses, reflections = [], []
        rospy.Subscriber("/instruction/status", String, lambda m: statuses.append(json.loads(m.data)))
        rospy.Subscriber("/e2map/reflection", Reflection, reflections.append)
        cam = rospy.Publisher("/camera/rgb/image_raw", Image, queue_size=20)
        events = rospy.Publisher("/e2map/event", Event, queue_size=5)
        instr = rospy.Publisher("/e2map/instruction", String, queue_size=1)
        for srv in (
            "/goal_selector/select_goals",
            "/instruction/execute",
            "/reflection/describe_event",
            "/e2map_server/get_emotion",
        ):
            rospy.wait_for_service(srv, timeout=40.0)

        def camera():
            while not rospy.is_shutdown():
                cam.publish(rgb_to_image(np.full((6, 8, 3), 90, np.uint8), stamp=rospy.Time.now()))
                time.sleep(0.05)

        threading.Thread(target=camera, daemon=True).start()
        deadline = time.monotonic() + 10.0
        while min(events.get_num_connections(), instr.get_num_connections()) == 0 and time.monotonic() < deadline:
            time.sleep(0.02)

        text = "go to the table, then go to the sofa"
        want = rospy.ServiceProxy("/goal_selector/select_goals", SelectGoals)(instruction=text)
        self.assertTrue(want.success, want.message)
        g1, g2 = [(round(g.pose.pose.position.x, 4), round(g.pose.pose.position.y, 4)) for g in want.goals]

        get_emotion = rospy.ServiceProxy("/e2map_server/get_emotion", GetEmotion)
        probe = PointStamped()
        probe.header.frame_id = "map"
        probe.point.x, probe.point.y = 3.225, 2.8
        before = get_emotion(point=probe).emotion

        instr.publish(String(data=text))
        deadline = time.monotonic() + 20.0
        while not mb.goals and time.monotonic() < deadline:
            time.sleep(0.02)
        self.assertEqual(mb.goals, [g1])
        time.sleep(1.2)  # > h of camera history before the event
        ev = Event()
        ev.header.stamp = rospy.Time.now()
        ev.header.frame_id = "map"
        ev.robot_pose = pose_stamped(3.225, 2.45, 1.5708, frame_id="map")
        ev.event_type = "collision"
        ev.object = "chair"
        ev.object_position.x = ev.object_position.y = float("nan")
        ev.distance = ev.robot_speed = ev.object_speed = float("nan")
        ev.source = "rostest"
        events.publish(ev)

        deadline = time.monotonic() + 30.0
        while (
            not any(s["state"] in ("succeeded", "failed", "ended_by_event") for s in statuses)
            and time.monotonic() < deadline
        ):
            time.sleep(0.05)
        final = statuses[-1]
        self.assertEqual(final["state"], "succeeded", statuses)
        self.assertEqual((final["goal"], final["total"], final["events"]), (2, 2, 1))
        self.assertEqual(mb.goals, [g1, g1, g2])  # goal 1 resumed after the event
        self.assertEqual(mb.outcomes, ["preempted", "succeeded", "succeeded"])
        order = [s["state"] for s in statuses]
        i_stop = order.index("stopped")
        self.assertEqual(order[i_stop - 1 : i_stop + 2], ["navigating", "stopped", "navigating"])
        self.assertIn("reflection received; resuming goal 1/2", statuses[i_stop + 1]["message"])
        self.assertEqual(len(reflections), 1)
        r = reflections[0]
        self.assertEqual(r.event.header.stamp, ev.header.stamp)
        self.assertTrue(r.map_updated, r.message)
        self.assertEqual((r.score, r.cells_updated), (4.0, 7))
        self.assertEqual(len(r.image_files), 3)
        self.assertGreater(get_emotion(point=probe).emotion, before)


if __name__ == "__main__":
    rostest.rosrun("e2map_llm_bridge", "llm_bridge_loop", TestBridgeLoop)
