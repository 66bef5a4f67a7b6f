#!/usr/bin/env python3
"""rostest node: every bad input to e2map_server is refused with a reason and changes nothing.

"Changes nothing" is checked three ways after each refused call: no message on
~cost_map_updates or ~emotion, and the full cost map a late subscriber gets is the same.
The server runs with ~emotion/score_min 0.01 so that a score whose Weber-Fechner factor
ln(s / T) is not above 1 (s <= T e = 0.136) passes the range check and reaches that check.
"""

import math
import os
import shutil
import sys
import tempfile
import unittest

import rospy
import rostest
from e2map_msgs.msg import EmotionGrid
from map_msgs.msg import OccupancyGridUpdate

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from server_check_utils import NS, ROOM_YAML, Recorder, ServerClient, write_pgm_map

ROBOT = (3.225, 2.45)


class ServerBadInputCheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("server_bad_input_check", anonymous=True)
        cls.srv = ServerClient()
        cls.tmp = tempfile.mkdtemp(prefix="e2map_server_bad_")
        cls.good_dir = os.path.join(cls.tmp, "room")
        r = cls.srv.save(path=cls.good_dir)
        assert r.success, r.message
        cls.initial = list(cls.srv.cost_map().data)
        cls.updates = Recorder(NS + "/cost_map_updates", OccupancyGridUpdate)
        cls.emotions = Recorder(NS + "/emotion", EmotionGrid)
        cls.updates.wait_connected()
        cls.emotions.wait_count(1)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def setUp(self):
        rospy.sleep(0.1)
        self.n_updates = len(self.updates.msgs)
        self.n_emotions = len(self.emotions.msgs)

    def assertUnchanged(self):
        rospy.sleep(0.3)
        self.assertEqual(len(self.updates.msgs), self.n_updates, "a cost_map_update was published")
        self.assertEqual(len(self.emotions.msgs), self.n_emotions, "an emotion grid was published")
        self.assertEqual(list(self.srv.cost_map().data), self.initial)

    def assertRefused(self, response, word):
        self.assertFalse(response.success, response.message)
        self.assertIn(word, response.message)
        if hasattr(response, "cells_updated"):
            self.assertEqual(response.cells_updated, 0)
        self.assertUnchanged()

    def test_nan_pose(self):
        self.assertRefused(self.srv.update_at(float("nan"), ROBOT[1], 5.0), "invalid_pose")

    def test_inf_pose(self):
        self.assertRefused(self.srv.update_at(ROBOT[0], float("inf"), 5.0), "invalid_pose")
        self.assertRefused(self.srv.update_at(ROBOT[0], ROBOT[1], 5.0, z=float("-inf")), "invalid_pose")

    def test_pose_outside_the_map(self):
        self.assertRefused(self.srv.update_at(9.0, 4.0, 5.0), "outside")
        self.assertRefused(self.srv.update_at(4.0, -0.01, 5.0), "outside")

    def test_score_out_of_range(self):
        self.assertRefused(self.srv.update_at(ROBOT[0], ROBOT[1], 6.5), "invalid_score")
        self.assertRefused(self.srv.update_at(ROBOT[0], ROBOT[1], 0.0), "invalid_score")
        self.assertRefused(self.srv.update_at(ROBOT[0], ROBOT[1], float("nan")), "invalid_score")

    def test_factor_not_above_one(self):
        # ln(0.1 / 0.05) = 0.69 <= 1: no Gaussian would widen
        self.assertLess(math.log(0.1 / 0.05), 1.0)
        self.assertRefused(self.srv.update_at(ROBOT[0], ROBOT[1], 0.1), "factor")

    def test_unknown_frame(self):
        r = self.srv.update_at(ROBOT[0], ROBOT[1], 5.0, frame="nowhere")
        self.assertRefused(r, "unknown_frame")
        self.assertIn("nowhere", r.message)
        g = self.srv.get_at(ROBOT[0], ROBOT[1], frame="nowhere")
        self.assertFalse(g.success)
        self.assertIn("nowhere", g.message)

    def test_unknown_object_label(self):
        r = self.srv.update_at(ROBOT[0], ROBOT[1], 5.0, obj="unicorn")
        self.assertRefused(r, "unknown_label")
        self.assertIn("unicorn", r.message)

    def test_get_emotion_outside_the_map(self):
        g = self.srv.get_at(-1.0, 2.0)
        self.assertFalse(g.success)
        self.assertIn("outside", g.message)
        g = self.srv.get_at(float("nan"), 2.0)
        self.assertFalse(g.success)

    def test_load_missing_path_keeps_the_old_map(self):
        missing = os.path.join(self.tmp, "does_not_exist")
        r = self.srv.load(path=missing)
        self.assertFalse(r.success)
        self.assertIn("does_not_exist", r.message)
        self.assertIn("old map kept", r.message)
        self.assertUnchanged()
        self.assertFalse(self.srv.load(path="").success)
        self.assertUnchanged()

    def test_load_damaged_map_keeps_the_old_map(self):
        broken = os.path.join(self.tmp, "broken")
        shutil.copytree(self.good_dir, broken)
        with open(os.path.join(broken, "emotion.npy"), "r+b") as f:
            f.truncate(200)  # header intact, data cut short
        r = self.srv.load(path=broken)
        self.assertFalse(r.success)
        self.assertIn("emotion.npy", r.message)
        self.assertUnchanged()
        # a map_server yaml pointing at a missing image
        yml = os.path.join(self.tmp, "noimage.yaml")
        with open(yml, "w") as f:
            f.write(
                "image: nothing.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\n"
            )
        r = self.srv.load(path=yml)
        self.assertFalse(r.success)
        self.assertIn("nothing.pgm", r.message)
        self.assertUnchanged()
        # the served map still answers
        self.assertTrue(self.srv.update_at(ROBOT[0], ROBOT[1], 5.0).success)
        self.assertTrue(self.srv.reset().success)
        rospy.sleep(0.3)

    def test_zz_empty_map(self):
        # runs last: replaces the served map by one with no obstacle, then restores the room
        empty = write_pgm_map(self.tmp, "empty", 40, 30)
        r = self.srv.load(path=empty)
        self.assertTrue(r.success, r.message)
        cost = self.srv.cost_map()
        self.assertEqual((cost.info.width, cost.info.height), (40, 30))
        self.assertEqual(set(cost.data), {0})
        rospy.sleep(0.2)
        n_up, n_emo = len(self.updates.msgs), len(self.emotions.msgs)
        u = self.srv.update_at(1.0, 0.75, 5.0)
        self.assertFalse(u.success)
        self.assertIn("empty_map", u.message)
        self.assertEqual(u.cells_updated, 0)
        rospy.sleep(0.3)
        self.assertEqual(len(self.updates.msgs), n_up)
        self.assertEqual(len(self.emotions.msgs), n_emo)
        self.assertEqual(set(self.srv.cost_map().data), {0})
        r = self.srv.load(path=self.good_dir)
        self.assertTrue(r.success, r.message)
        self.assertEqual(list(self.srv.cost_map().data), self.initial)
        self.assertTrue(os.path.isfile(ROOM_YAML))


if __name__ == "__main__":
    rostest.rosrun("e2map_core_ros", "server_bad_input", ServerBadInputCheck, sys.argv)
