#!/usr/bin/env python3
"""rostest: the instruction node drives goals in order through a fake move_base and
handles events (stop, wait for the reflection, resume / end the episode).

The test node plays the goal selector (a select_goals service that returns one goal per
word "a"/"b"/"c"/"d" of the instruction, at x = 1, 2, 3, 4) and move_base (a
SimpleActionServer that records each goal and succeeds after 0.2 s, or holds a goal
until it is cancelled when the test asks for it).
"""

import json
import threading
import time
import unittest

import actionlib
import rospy
import rostest
from e2map_llm_bridge_ros.msg_convert import pose_stamped
from e2map_msgs.msg import Event, Goal, Reflection
from e2map_msgs.srv import SelectGoals, SelectGoalsResponse
from move_base_msgs.msg import MoveBaseAction, MoveBaseResult
from std_msgs.msg import String

WORD_X = {"a": 1.0, "b": 2.0, "c": 3.0, "d": 4.0}


class FakeMoveBase:
    def __init__(self, name):
        self.goals = []  # x of each goal received, in order
        self.outcomes = []  # (x, "succeeded" | "preempted")
        self.hold = set()  # x values held until cancelled (once each)
        self.lock = threading.Lock()
        self.server = actionlib.SimpleActionServer(name, MoveBaseAction, self.execute, auto_start=False)
        self.server.start()

    def execute(self, goal):
        x = round(goal.target_pose.pose.position.x, 3)
        with self.lock:
            self.goals.append(x)
            held = x in self.hold
            self.hold.discard(x)
        end = time.monotonic() + (30.0 if held else 0.2)
        while time.monotonic() < end and not rospy.is_shutdown():
            if self.server.is_preempt_requested():
                self.outcomes.append((x, "preempted"))
                self.server.set_preempted()
                return
            time.sleep(0.01)
        self.outcomes.append((x, "succeeded"))
        self.server.set_succeeded(MoveBaseResult())


def select_goals(req):
    words = req.instruction.split()
    if "fail" in words:
        return SelectGoalsResponse(success=False, message="grounding: no object 'fail' on the map")
    resp = SelectGoalsResponse(success=True, message="ok", backend="test:fake")
    for w in words:
        if w in WORD_X:
            resp.goals.append(Goal(api="go_to", objects=[w], pose=pose_stamped(WORD_X[w], 0.5, 0.0)))
    resp.code = "\n".join('go_to("%s")' % g.objects[0] for g in resp.goals)
    return resp


class Status:
    def __init__(self, topic):
        self.items = []
        rospy.Subscriber(topic, String, lambda m: self.items.append(json.loads(m.data)))

    def wait_state(self, states, timeout=15.0, after=0):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            for s in self.items[after:]:
                if s["state"] in states:
                    return s
            time.sleep(0.02)
        return None


def make_event(t, kind="collision"):
    ev = Event()
    ev.header.stamp = t
    ev.header.frame_id = "map"
    ev.robot_pose = pose_stamped(2.0, 0.5, 0.0)
    ev.event_type = kind
    ev.object = "chair"
    ev.object_position.x = float("nan")
    ev.distance = float("nan")
    ev.robot_speed = float("nan")
    ev.object_speed = float("nan")
    ev.source = "rostest"
    return ev


class TestInstructionNode(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_instruction")
        cls.select = rospy.Service("/goal_selector/select_goals", SelectGoals, select_goals)
        cls.mb = FakeMoveBase("move_base")
        cls.mb_end = FakeMoveBase("move_base_end")
        cls.status = Status("/instruction/status")
        cls.status_end = Status("/instruction_end/status")
        cls.instr_pub = rospy.Publisher("/e2map/instruction", String, queue_size=1)
        cls.event_pub = rospy.Publisher("/e2map/event", Event, queue_size=5)
        cls.event_end_pub = rospy.Publisher("/e2map/event_end", Event, queue_size=5)
        cls.refl_pub = rospy.Publisher("/e2map/reflection", Reflection, queue_size=5)
        rospy.wait_for_service("/instruction/execute", timeout=30.0)
        rospy.wait_for_service("/instruction_end/execute", timeout=30.0)
        execute = rospy.ServiceProxy("/instruction/execute", SelectGoals)
        cls.execute = execute
        cls.execute_end = rospy.ServiceProxy("/instruction_end/execute", SelectGoals)

    def setUp(self):
        self.mb.goals.clear()
        self.mb.outcomes.clear()
        self.mb_end.goals.clear()
        self.mb_end.outcomes.clear()

    def wait_subscribers(self, pub):
        deadline = time.monotonic() + 10.0
        while pub.get_num_connections() == 0 and time.monotonic() < deadline:
            time.sleep(0.02)
        self.assertGreater(pub.get_num_connections(), 0, "nobody subscribes %s" % pub.name)

    def test_1_goals_in_order_via_service(self):
        n0 = len(self.status.items)
        resp = self.execute(instruction="go to c then a then b")
        self.assertTrue(resp.success, resp.message)
        self.assertEqual([g.objects[0] for g in resp.goals], ["c", "a", "b"])
        final = self.status.wait_state({"succeeded", "failed", "ended_by_event", "cancelled"}, after=n0)
        self.assertIsNotNone(final, "no final status")
        self.assertEqual(final["state"], "succeeded", final)
        self.assertEqual((final["goal"], final["total"], final["events"]), (3, 3, 0))
        self.assertEqual(final["instruction"], "go to c then a then b")
        self.assertEqual(self.mb.goals, [3.0, 1.0, 2.0])
        reached = [s["goal"] for s in self.status.items[n0:] if s["state"] == "reached"]
        self.assertEqual(reached, [1, 2, 3])

    def test_2_instruction_topic(self):
        self.wait_subscribers(self.instr_pub)
        n0 = len(self.status.items)
        self.instr_pub.publish(String(data="d a"))
        final = self.status.wait_state({"succeeded", "failed"}, after=n0)
        self.assertIsNotNone(final)
        self.assertEqual(final["state"], "succeeded", final)
        self.assertEqual(self.mb.goals, [4.0, 1.0])

    def test_3_planning_failure_is_reported(self):
        n0 = len(self.status.items)
        resp = self.execute(instruction="go to fail")
        self.assertFalse(resp.success)
        self.assertIn("no object 'fail'", resp.message)
        final = self.status.wait_state({"failed"}, after=n0, timeout=5.0)
        self.assertIsNotNone(final)
        self.assertIn("planning failed", final["message"])
        self.assertEqual(self.mb.goals, [])

    def test_4_event_stops_then_resumes_after_reflection(self):
        self.wait_subscribers(self.event_pub)
        self.wait_subscribers(self.refl_pub)
        self.mb.hold.add(2.0)
        n0 = len(self.status.items)
        self.assertTrue(self.execute(instruction="a b c").success)
        deadline = time.monotonic() + 10.0
        while self.mb.goals[-1:] != [2.0] and time.monotonic() < deadline:
            time.sleep(0.02)
        self.assertEqual(self.mb.goals, [1.0, 2.0])
        ev = make_event(rospy.Time(1234, 5678))
        self.event_pub.publish(ev)
        stopped = self.status.wait_state({"stopped"}, after=n0, timeout=10.0)
        self.assertIsNotNone(stopped)
        self.assertEqual(stopped["goal"], 2)
        deadline = time.monotonic() + 10.0
        while (2.0, "preempted") not in self.mb.outcomes and time.monotonic() < deadline:
            time.sleep(0.02)
        self.assertIn((2.0, "preempted"), self.mb.outcomes)  # the robot was stopped
        time.sleep(0.3)
        self.assertEqual(self.mb.goals, [1.0, 2.0])  # waits for the reflection, no resend yet
        refl = Reflection()
        refl.event = ev
        refl.score = 5.0
        self.refl_pub.publish(refl)
        final = self.status.wait_state({"succeeded", "failed", "ended_by_event"}, after=n0)
        self.assertIsNotNone(final)
        self.assertEqual(final["state"], "succeeded", final)
        self.assertEqual(final["events"], 1)
        self.assertEqual(self.mb.goals, [1.0, 2.0, 2.0, 3.0])  # goal 2 resumed, then goal 3

    def test_5_on_event_end_ends_episode(self):
        self.wait_subscribers(self.event_end_pub)
        self.mb_end.hold.add(1.0)
        n0 = len(self.status_end.items)
        self.assertTrue(self.execute_end(instruction="a b").success)
        deadline = time.monotonic() + 10.0
        while not self.mb_end.goals and time.monotonic() < deadline:
            time.sleep(0.02)
        self.event_end_pub.publish(make_event(rospy.Time(99, 0), "near_miss"))
        # no reflection is published: the node gives up after reflection_timeout (1 s)
        final = self.status_end.wait_state({"succeeded", "failed", "ended_by_event"}, after=n0)
        self.assertIsNotNone(final)
        self.assertEqual(final["state"], "ended_by_event", final)
        self.assertEqual((final["goal"], final["events"]), (0, 1))
        self.assertIn("no reflection within 1.0 s", final["message"])
        self.assertEqual(self.mb_end.goals, [1.0])
        self.assertEqual(self.mb_end.outcomes, [(1.0, "preempted")])


if __name__ == "__main__":
    rostest.rosrun("e2map_llm_bridge", "instruction_node", TestInstructionNode)
