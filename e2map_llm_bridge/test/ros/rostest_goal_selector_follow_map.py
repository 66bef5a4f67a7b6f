#!/usr/bin/env python3
"""rostest: the goal selector's vocabulary follows e2map_server's map.

Both nodes serve the same E2Map directory (the server with autosave). Before the event, "go
to the barel" is refused: the room has no barrel, so no goal. Then an event's points in an
open spot are merged by the server as a new object "barrel" (novel_objects: merge), which it
writes as a new generation of the directory. The goal selector reloads it at the next
request: the misspelt "barel" is corrected to the new label, the goal lies next to the
points, and the correction is in the response and on ~result.
"""

import math
import unittest

import rospy
import rostest
from e2map_msgs.srv import SelectGoals, UpdateEmotion
from geometry_msgs.msg import Point, Point32, PoseStamped
from goal_result_recorder import GoalResultRecorder

from e2map_llm_bridge.e2map_io import load_e2map

SERVER = "/e2map_server"


def open_spot(m, clear=10):
    """Map-frame centre (x, y) of a free cell whose surroundings (``clear`` cells) are free."""
    free = m.free_mask()
    for iy in range(clear + 6, m.height - clear - 6):
        for ix in range(clear, m.width - clear):
            if free[iy - clear - 6 : iy + clear + 1, ix - clear : ix + clear + 1].all():
                x, y = m.cell_center(ix, iy)
                return float(x), float(y)
    raise AssertionError("no open spot in the room")


class TestGoalSelectorFollowsMap(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_goal_selector_follow_map")
        rospy.wait_for_service("/goal_selector/select_goals", timeout=40.0)
        rospy.wait_for_service(SERVER + "/update_emotion", timeout=40.0)
        cls.select = rospy.ServiceProxy("/goal_selector/select_goals", SelectGoals)
        cls.update = rospy.ServiceProxy(SERVER + "/update_emotion", UpdateEmotion)
        cls.map_dir = rospy.get_param("/goal_selector/map")
        cls.results = GoalResultRecorder()

    def wait_results(self, count, timeout=10.0):
        rec = self.results.nth(count, timeout)
        self.assertIsNotNone(rec, "fewer than %d ~result records" % count)
        return rec

    def merge_barrel(self, x, y):
        """The server merges a 3 x 3 cell block of points at (x, y) as the object "barrel"."""
        res = load_e2map(self.map_dir).resolution
        pts = [Point32(x=x + dx * res, y=y + dy * res, z=0.2) for dx in (-1, 0, 1) for dy in (-1, 0, 1)]
        pose = PoseStamped()
        pose.header.frame_id = "map"
        pose.pose.position.x, pose.pose.position.y = x, y - 6 * res
        pose.pose.orientation.w = 1.0
        nan = Point(x=float("nan"), y=float("nan"), z=0.0)
        return self.update(robot_pose=pose, score=6.0, object="barrel", anchor=nan, object_points=pts)

    def test_merged_object_joins_the_vocabulary(self):
        text = "go to the barel"
        before = self.select(instruction=text)
        self.assertFalse(before.success)
        self.assertEqual(len(before.goals), 0)
        self.assertIn("no 'barel' in the map", before.message)
        self.assertFalse(self.wait_results(1)["success"])

        x, y = open_spot(load_e2map(self.map_dir))
        r = self.merge_barrel(x, y)
        self.assertTrue(r.success, r.message)
        self.assertIn("merged", r.message)
        self.assertTrue(r.persisted, r.message)  # the new generation is on disk

        after = self.select(instruction=text)
        self.assertTrue(after.success, after.message)
        self.assertEqual(after.code, 'go_to("barrel")')
        self.assertEqual(after.message, "1 goal(s); corrected 'barel' to 'barrel'")
        (g,) = after.goals
        c = g.object_centroids[0]
        self.assertLess(math.hypot(c.x - x, c.y - y), 0.06)  # the merged cells' centroid
        p = g.pose.pose.position
        self.assertLess(math.hypot(p.x - x, p.y - y), 1.0)  # next to the barrel
        rec = self.wait_results(2)
        self.assertTrue(rec["success"])
        self.assertEqual(rec["corrections"], [{"word": "barel", "label": "barrel"}])
        self.assertEqual(rec["goals"][0]["labels"], ["barrel"])
        # the rest of the room is served as before
        self.assertTrue(self.select(instruction="go to the sofa").success)


if __name__ == "__main__":
    rostest.rosrun("e2map_llm_bridge", "goal_selector_follow_map", TestGoalSelectorFollowsMap)
