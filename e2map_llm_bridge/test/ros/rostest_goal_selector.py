#!/usr/bin/env python3
"""rostest: the goal_selector node's ~select_goals on the sample room (offline backend).

The node's answers are compared with the library run directly in this test on the same
map (so the ROS side, poses, frames, order and centroids, is checked exactly), and with
the room's object boxes (config/maps/room/objects.yaml) for what a user expects:
go_right_of(table) lies right of the table, go_between(table, sofa) between them.
The offline parser works on the map's labels: a misspelt object is corrected, grounded on
the right object and reported (message, ~result); an object the room lacks is refused
with the nearest labels and no goal.
"""

import os
import unittest

import rospy
import rostest
import yaml
from e2map_llm_bridge_ros.msg_convert import pose_stamped, yaw_of
from e2map_msgs.srv import SelectGoals
from goal_result_recorder import GoalResultRecorder

from e2map_llm_bridge.config import load_config
from e2map_llm_bridge.e2map_io import load_e2map
from e2map_llm_bridge.encoders import HashingEncoder
from e2map_llm_bridge.goal_resolver import GoalResolver
from e2map_llm_bridge.goal_selector import GoalSelector

ROOM = os.path.normpath(
    os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "config", "maps", "room", "objects.yaml")
)


def boxes():
    with open(ROOM) as f:
        objs = yaml.safe_load(f)["objects"]
    out = {}
    for o in objs:
        (cx, cy), (sx, sy) = o["center"], o["size"]
        out[o["name"]] = (cx - sx / 2, cy - sy / 2, cx + sx / 2, cy + sy / 2)
    return out


class TestGoalSelectorNode(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_goal_selector")
        rospy.wait_for_service("/goal_selector/select_goals", timeout=40.0)
        cls.select = rospy.ServiceProxy("/goal_selector/select_goals", SelectGoals)
        cls.map = load_e2map(rospy.get_param("/goal_selector/map"))
        cfg = load_config(rospy.get_param("/goal_selector/models_config")).with_overrides(backend="offline")
        cls.selector = GoalSelector(cfg)
        cls.resolver = GoalResolver(cls.map, HashingEncoder(64), cfg.goals, cfg.grounding)
        cls.boxes = boxes()
        cls.results = GoalResultRecorder()

    def result_of(self, text, timeout=10.0):
        """The newest ~result record of ``text`` (the node publishes it before it answers)."""
        rec = self.results.of(text, timeout)
        if rec is None:
            self.fail("no ~result for %r" % text)
        return rec

    def expect(self, text, start=None):
        plan = self.selector.plan(text, matcher=self.resolver.grounder)
        return plan, self.resolver.resolve(plan, start)

    def check_same(self, resp, text, start=None):
        plan, goals = self.expect(text, start)
        self.assertTrue(resp.success, resp.message)
        self.assertEqual(resp.message, "%d goal(s)" % len(goals))
        self.assertEqual(resp.code, plan.code)
        self.assertEqual(resp.backend, "offline:rule-parser")
        self.assertEqual(len(resp.goals), len(goals))
        for got, want in zip(resp.goals, goals):
            self.assertEqual(got.api, want.api)
            self.assertEqual(list(got.objects), want.objects)
            self.assertEqual(got.pose.header.frame_id, "map")
            self.assertAlmostEqual(got.pose.pose.position.x, want.x, places=6)
            self.assertAlmostEqual(got.pose.pose.position.y, want.y, places=6)
            self.assertAlmostEqual(yaw_of(got.pose.pose.orientation), want.yaw, places=5)
            self.assertEqual(len(got.object_centroids), len(want.objects))
            for c, w in zip(got.object_centroids, want.object_centroids):
                self.assertAlmostEqual(c.x, w[0], places=6)
                self.assertAlmostEqual(c.y, w[1], places=6)
        return resp

    def test_directional_then_go_to(self):
        text = "go to the right side of the table, then go to the picture"
        resp = self.check_same(self.select(instruction=text), text)
        self.assertEqual(resp.code, 'go_right_of("table")\ngo_to("picture")')
        right, picture = resp.goals
        x0, y0, x1, y1 = self.boxes["table"]
        self.assertGreater(right.pose.pose.position.x, x1)  # right = +x of the map
        self.assertLess(abs(right.pose.pose.position.y - 4.2), 0.4)  # level with the table
        self.assertAlmostEqual(right.object_centroids[0].x, 3.2, delta=0.1)
        self.assertAlmostEqual(right.object_centroids[0].y, 4.2, delta=0.1)
        px = picture.pose.pose.position
        self.assertLess(px.x, 1.2)  # next to the picture on the west wall
        self.assertLess(abs(px.y - 3.5), 0.6)

    def test_between_with_start_pose(self):
        text = "go between the table and the sofa"
        start = pose_stamped(6.0, 2.0, 0.0, frame_id="map")
        resp = self.check_same(self.select(instruction=text, start=start), text, (6.0, 2.0))
        g = resp.goals[0]
        self.assertEqual((g.api, list(g.objects)), ("go_between", ["table", "sofa"]))
        p = g.pose.pose.position
        self.assertTrue(1.4 < p.x < 3.2 and 4.6 < p.y < 6.5, (p.x, p.y))

    def test_go_to_depends_on_start(self):
        text = "go to the table"
        near_a = self.select(instruction=text, start=pose_stamped(6.5, 4.2, 0.0, frame_id="map"))
        near_b = self.select(instruction=text, start=pose_stamped(0.8, 4.2, 0.0, frame_id="map"))
        self.check_same(near_a, text, (6.5, 4.2))
        self.check_same(near_b, text, (0.8, 4.2))
        self.assertGreater(near_a.goals[0].pose.pose.position.x, 3.2)
        self.assertLess(near_b.goals[0].pose.pose.position.x, 3.2)

    def test_misspelt_object_is_corrected(self):
        text = "go to the refrigerater"
        resp = self.select(instruction=text)
        self.assertTrue(resp.success, resp.message)
        self.assertEqual(resp.code, 'go_to("refrigerator")')
        self.assertEqual(resp.message, "1 goal(s); corrected 'refrigerater' to 'refrigerator'")
        want = self.resolver.resolve([("go_to", ["refrigerator"])])[0]  # as if spelt right
        (g,) = resp.goals
        self.assertEqual(list(g.objects), ["refrigerator"])
        self.assertAlmostEqual(g.pose.pose.position.x, want.x, places=6)
        self.assertAlmostEqual(g.pose.pose.position.y, want.y, places=6)
        x0, y0, x1, y1 = self.boxes["refrigerator"]
        c = g.object_centroids[0]
        self.assertTrue(x0 < c.x < x1 and y0 < c.y < y1, (c.x, c.y))
        rec = self.result_of(text)
        self.assertTrue(rec["success"])
        self.assertEqual(rec["corrections"], [{"word": "refrigerater", "label": "refrigerator"}])
        self.assertEqual(rec["goals"][0]["labels"], ["refrigerator"])

    def test_absent_object_is_refused_without_goals(self):
        text = "go to the sofa, then the spaceship"
        resp = self.select(instruction=text)
        self.assertFalse(resp.success)
        self.assertEqual(len(resp.goals), 0)  # not even the sofa: the whole plan is refused
        self.assertEqual(resp.code, "")
        self.assertTrue(resp.message.startswith("bad_instruction: no 'spaceship' in the map; nearest: "), resp.message)
        rec = self.result_of(text)
        self.assertFalse(rec["success"])
        self.assertEqual(rec["error_code"], "bad_instruction")
        self.assertEqual(rec["goals"], [])
        self.assertIn("spaceship", rec["message"])

    def test_bad_requests(self):
        empty = self.select(instruction="   ")
        self.assertFalse(empty.success)
        self.assertIn("empty instruction", empty.message)
        nonsense = self.select(instruction="sing a song")
        self.assertFalse(nonsense.success)
        self.assertNotEqual(nonsense.message, "")
        wrong_frame = self.select(instruction="go to the table", start=pose_stamped(1.0, 1.0, 0.0, "odom"))
        self.assertFalse(wrong_frame.success)
        self.assertIn("frame 'odom'", wrong_frame.message)
        # the node is still serving after refusals
        self.assertTrue(self.select(instruction="go to the sofa").success)


if __name__ == "__main__":
    rostest.rosrun("e2map_llm_bridge", "goal_selector_node", TestGoalSelectorNode)
