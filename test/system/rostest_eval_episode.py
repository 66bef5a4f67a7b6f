#!/usr/bin/env python3
"""Rostest node of test/system/eval_episode.test: reads the episode runner's result file and
checks what a user of the evaluation relies on. Static room: the episode succeeds without an
event. Danger sign, human wall, dynamic door: the episode ends with one ground-truth event of
the scenario's actor (its label, near its position), the reflection of that event updated the
map, and the emotion cost around the object involved rose (cost maps before and after).
"""

import json
import math
import os
import sys
import time
import unittest

import numpy as np
import rospy
import rostest

EXPECTED = {
    "danger_sign": ("danger_sign", "danger sign"),
    "human_wall": ("human_appeared", "person"),
    "dynamic_door": ("door_opened", "door"),
}
WAIT_S = 170.0


class EvalEpisodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.scenario = rospy.get_param("~scenario")
        path = rospy.get_param("~result")
        deadline = time.time() + WAIT_S
        cls.data = None
        while time.time() < deadline and not rospy.is_shutdown():
            if os.path.exists(path):
                with open(path, encoding="utf-8") as f:
                    data = json.load(f)
                if data.get("total", 0) >= 1:
                    cls.data = data
                    break
            time.sleep(0.5)
        cls.base = os.path.splitext(path)[0]

    def test_episode(self):
        self.assertIsNotNone(self.data, "no episode result within %.0f s" % WAIT_S)
        ep = self.data["episodes"][0]
        rospy.loginfo("%s: %s, events %s", self.scenario, ep["reason"], [e["event_type"] for e in ep["events"]])
        self.assertGreater(len(ep["path"]), 5, "the robot's path was not recorded")
        if self.scenario == "static":
            self.assertEqual(ep["events"], [])
            self.assertTrue(ep["success"], ep["reason"])
            self.assertEqual(ep["goals_reached"], ep["goals_total"])
            return
        event_type, label = EXPECTED[self.scenario]
        self.assertFalse(ep["success"], "the first episode should meet the %s" % label)
        self.assertEqual([e["event_type"] for e in ep["events"]], [event_type])
        ev = ep["events"][0]
        self.assertEqual(ev["object"], label)
        self.assertEqual(len(ep["reflections"]), 1, "no reflection of the event")
        refl = ep["reflections"][0]
        self.assertTrue(refl["map_updated"], refl["message"])
        self.assertGreater(refl["cells_updated"], 0)
        self.assertTrue(refl["description"])
        before = np.load(self.base + "_cost_before.npy").astype(int)
        after = np.load(self.base + "_cost_after.npy").astype(int)
        meta = self.data["cost_map_meta"]
        ox, oy = meta["origin"]
        r = meta["resolution"]
        px, py = ev["object_position"]
        ys, xs = np.mgrid[0 : before.shape[0], 0 : before.shape[1]]
        near = np.hypot(ox + (xs + 0.5) * r - px, oy + (ys + 0.5) * r - py) < 0.8
        free = (before >= 0) & (before < 100)
        rise = (after[near & free] - before[near & free]).clip(0).sum() + 100 * (
            (after[near] == 100) & (before[near] < 100)
        ).sum()
        self.assertGreater(rise, 50, "the cost around %s at (%.2f, %.2f) did not rise" % (label, px, py))
        self.assertTrue(math.isfinite(ep["hazard_min_distance"][sorted(ep["hazard_min_distance"])[0]]))


if __name__ == "__main__":
    rospy.init_node("rostest_eval_episode")
    rostest.rosrun("e2map_tests", "rostest_eval_episode", EvalEpisodeTest, sys.argv)
