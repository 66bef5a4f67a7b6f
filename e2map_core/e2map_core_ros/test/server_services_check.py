#!/usr/bin/env python3
"""rostest node: e2map_server services, latched topics, update windows, save/load round trip.

The server runs on the sample room (config/maps/room, 160 x 160 cells at 0.05 m, 3288
occupied cells) with its object labels. The scripted event: the robot at (3.225, 2.45),
0.525 m below the chair (cells 59..68 x 59..68), score 5.
"""

import math
import os
import shutil
import sys
import tempfile
import unittest

import numpy as np
import rospy
import rostest
import yaml
from e2map_msgs.msg import EmotionGrid
from map_msgs.msg import OccupancyGridUpdate

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from server_check_utils import NS, REFERENCE, SIGMA0, Recorder, ServerClient, apply_update

W = H = 160
OCCUPIED = 3288
ROBOT = (3.225, 2.45)  # centre of cell (64, 48)
NEAREST = 59 * W + 64  # bottom boundary cell of the chair straight above the robot
SCORE = 5.0
FACTOR = math.log(SCORE / 0.05)  # Weber-Fechner factor ln(s / T) = ln(100)


class ServerServicesCheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("server_services_check", anonymous=True)
        cls.srv = ServerClient()
        cls.tmp = tempfile.mkdtemp(prefix="e2map_server_services_")
        cls.initial = cls.srv.cost_map()

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def setUp(self):
        r = self.srv.reset()
        self.assertTrue(r.success, r.message)

    def test_late_subscriber_gets_the_maps(self):
        rospy.sleep(0.5)  # subscribe well after the server published
        cost = self.srv.cost_map()
        self.assertEqual(cost.header.frame_id, "map")
        self.assertEqual((cost.info.width, cost.info.height), (W, H))
        self.assertAlmostEqual(cost.info.resolution, 0.05, places=6)
        self.assertEqual(cost.info.origin.position.x, 0.0)
        data = np.array(cost.data, dtype=np.int16)
        self.assertEqual(int((data == 100).sum()), OCCUPIED)
        self.assertEqual(int((data == -1).sum()), 0)
        self.assertTrue(((data >= 0) & (data <= 100)).all())
        # a free cell in the middle of the room, 0.9 m from any obstacle: no emotion
        self.assertEqual(data[40 * W + 40], 0)
        # the free cell just below the chair's boundary gets cost from its Gaussians
        self.assertGreater(data[58 * W + 64], 0)
        self.assertLess(data[58 * W + 64], 100)

        occ = self.srv.occupancy()
        occ_data = np.array(occ.data, dtype=np.int16)
        self.assertEqual(int((occ_data == 100).sum()), OCCUPIED)
        self.assertTrue(((occ_data == 100) == (data == 100)).all())

        emo = self.srv.emotion()
        self.assertEqual((emo.info.width, emo.info.height), (W, H))
        self.assertAlmostEqual(emo.max_value, REFERENCE, places=6)
        field = np.array(emo.data)
        self.assertEqual(field[40 * W + 40], 0.0)
        # cost = min(99, round(99 E / reference)) on free cells
        self.assertEqual(data[58 * W + 64], min(99, int(round(99.0 * field[58 * W + 64] / REFERENCE))))

    def test_update_publishes_only_the_changed_window(self):
        before = self.srv.cost_map()
        emo_before = np.array(self.srv.emotion().data)
        updates = Recorder(NS + "/cost_map_updates", OccupancyGridUpdate)
        emotions = Recorder(NS + "/emotion", EmotionGrid)
        self.assertTrue(updates.wait_connected())
        self.assertTrue(emotions.wait_count(1))  # latched: the current field at once
        rospy.sleep(0.2)

        r = self.srv.update_at(ROBOT[0], ROBOT[1], SCORE)
        self.assertTrue(r.success, r.message)
        self.assertEqual(r.cells_updated, 7)
        self.assertTrue(updates.wait_count(1))
        self.assertTrue(emotions.wait_count(2))
        rospy.sleep(0.3)
        self.assertEqual(len(updates.msgs), 1)
        up = updates.msgs[0]
        updates.close()
        emotions.close()
        self.assertEqual(up.header.frame_id, "map")
        self.assertEqual(len(up.data), up.width * up.height)
        # the window lies around the chair's bottom side and reaches towards the robot
        self.assertLessEqual(up.x, 64)
        self.assertGreater(up.x + up.width, 64)
        self.assertLess(up.y, 59)
        self.assertLess(up.width * up.height, W * H // 4)

        after = self.srv.cost_map()
        merged = apply_update(before.data, W, up)
        self.assertEqual(list(after.data), merged)  # the window holds every change
        b = np.array(before.data, dtype=np.int16).reshape(H, W)
        a = np.array(after.data, dtype=np.int16).reshape(H, W)
        inside = np.zeros((H, W), dtype=bool)
        inside[up.y : up.y + up.height, up.x : up.x + up.width] = True
        self.assertTrue((a[~inside] == b[~inside]).all())
        self.assertGreater(int((a[inside] != b[inside]).sum()), 0)
        # emotion only grows (Gaussians never shrink) and grows towards the robot
        self.assertTrue((a >= b).all())
        self.assertGreater(a[55, 64], b[55, 64])
        emo_after = np.array(emotions.msgs[-1].data)
        self.assertGreater(emo_after[55 * W + 64], emo_before[55 * W + 64])

        g = self.srv.get_at(ROBOT[0], 2.775)  # cell (64, 55)
        self.assertTrue(g.success, g.message)
        self.assertEqual(g.cost, a[55, 64])
        self.assertAlmostEqual(g.emotion, emo_after[55 * W + 64], places=6)

    def test_reset_restores_the_initial_cost(self):
        r = self.srv.update_at(ROBOT[0], ROBOT[1], SCORE)
        self.assertTrue(r.success, r.message)
        self.assertNotEqual(list(self.srv.cost_map().data), list(self.initial.data))
        updates = Recorder(NS + "/cost_map_updates", OccupancyGridUpdate)
        self.assertTrue(updates.wait_connected())
        rr = self.srv.reset()
        self.assertTrue(rr.success, rr.message)
        self.assertEqual(rr.cells_reset, OCCUPIED)
        self.assertTrue(updates.wait_count(1))
        updates.close()
        self.assertEqual(list(self.srv.cost_map().data), list(self.initial.data))
        self.assertTrue(self.srv.get_at(ROBOT[0], 2.775).cost == self.initial.data[55 * W + 64])

    def test_update_in_another_frame_goes_through_tf(self):
        # static tf map -> odom: odom origin at (1, 0.5) in map; the same place in odom
        ox, oy = ROBOT[0] - 1.0, ROBOT[1] - 0.5
        g_map = self.srv.get_at(3.225, 2.925)
        g_odom = self.srv.get_at(3.225 - 1.0, 2.925 - 0.5, frame="odom")
        self.assertTrue(g_odom.success, g_odom.message)
        self.assertEqual(g_odom.message, g_map.message)  # same cell
        r = self.srv.update_at(ox, oy, SCORE, frame="odom")
        self.assertTrue(r.success, r.message)
        in_odom = list(self.srv.cost_map().data)
        self.srv.reset()
        r = self.srv.update_at(ROBOT[0], ROBOT[1], SCORE, frame="map")
        self.assertTrue(r.success, r.message)
        self.assertEqual(in_odom, list(self.srv.cost_map().data))

    def test_object_label_restricts_the_update(self):
        # between the chair (top side y = 3.45) and the table (bottom side y = 3.8), nearer
        # the chair: without a label the chair would be updated, with "table" the table is
        r = self.srv.update_at(3.225, 3.62, SCORE, obj="table")
        self.assertTrue(r.success, r.message)
        self.assertEqual(r.cells_updated, 7)
        save_dir = os.path.join(self.tmp, "labelled")
        self.assertTrue(self.srv.save(path=save_dir).success)
        cells = np.load(os.path.join(save_dir, "emotion_cells.npy"))
        params = np.load(os.path.join(save_dir, "emotion.npy"))
        labels = np.load(os.path.join(save_dir, "labels.npy"))
        with open(os.path.join(save_dir, "e2map.yaml")) as f:
            names = yaml.safe_load(f)["label_names"]
        widened = cells[(params[:, 0] > SIGMA0 * 1.0001) | (params[:, 1] > SIGMA0 * 1.0001)]
        self.assertEqual(len(widened), 7)
        for c in widened:
            self.assertEqual(names[labels.flat[c] - 1], "table")

    def test_save_load_round_trip_keeps_the_experience(self):
        initial_dir = os.path.join(self.tmp, "initial")
        self.assertTrue(self.srv.save(path=initial_dir).success)
        r = self.srv.update_at(ROBOT[0], ROBOT[1], SCORE)
        self.assertTrue(r.success, r.message)
        updated = list(self.srv.cost_map().data)
        out = os.path.join(self.tmp, "updated")
        s = self.srv.save(path=out)
        self.assertTrue(s.success, s.message)
        for f in ("e2map.yaml", "occupancy.yaml", "occupancy.pgm", "emotion.npy", "emotion_cells.npy"):
            self.assertTrue(os.path.isfile(os.path.join(out, f)), f)

        # Eq. 4-5 on the nearest cell: approach straight from -y, so only sigma_y widens,
        # by ln(s / T); w grows by the same factor so the peak value is kept.
        cells0 = np.load(os.path.join(initial_dir, "emotion_cells.npy"))
        p0 = np.load(os.path.join(initial_dir, "emotion.npy"))
        cells1 = np.load(os.path.join(out, "emotion_cells.npy"))
        p1 = np.load(os.path.join(out, "emotion.npy"))
        self.assertEqual(p1.shape, (OCCUPIED, 3))
        self.assertTrue((cells0 == cells1).all())
        k = int(np.searchsorted(cells1, NEAREST))
        self.assertEqual(int(cells1[k]), NEAREST)
        self.assertAlmostEqual(float(p1[k, 0]), SIGMA0, places=6)
        self.assertAlmostEqual(float(p1[k, 1]), SIGMA0 * FACTOR, places=5)
        self.assertAlmostEqual(float(p1[k, 2]) / float(p0[k, 2]), FACTOR, places=4)
        changed = np.nonzero((p1 != p0).any(axis=1))[0]
        self.assertEqual(len(changed), 7)
        self.assertEqual(sorted(int(cells1[i]) for i in changed), [59 * W + ix for ix in range(61, 68)])
        for i in changed:
            peak0 = p0[i, 2] / (p0[i, 0] * p0[i, 1])
            peak1 = p1[i, 2] / (p1[i, 0] * p1[i, 1])
            self.assertAlmostEqual(float(peak1 / peak0), 1.0, places=5)
            self.assertGreaterEqual(float(p1[i, 0]), float(p0[i, 0]))
            self.assertGreaterEqual(float(p1[i, 1]), float(p0[i, 1]))

        # back to the initial emotion, then load the saved map: the update is back
        self.srv.reset()
        self.assertEqual(list(self.srv.cost_map().data), list(self.initial.data))
        ld = self.srv.load(path=os.path.join(out, "e2map.yaml"))  # the header file works too
        self.assertTrue(ld.success, ld.message)
        self.assertEqual(list(self.srv.cost_map().data), updated)
        # "" saves back into the loaded E2Map directory (not a folder named e2map.yaml)
        s2 = self.srv.save(path="")
        self.assertTrue(s2.success, s2.message)
        self.assertEqual(s2.message, "saved to '%s'" % out)
        self.assertTrue(os.path.isfile(os.path.join(out, "e2map.yaml")))
        # leave the served map as the class started with it (labels included)
        ld = self.srv.load(path=os.path.join(self.tmp, "initial"))
        self.assertTrue(ld.success, ld.message)


if __name__ == "__main__":
    rostest.rosrun("e2map_core_ros", "server_services", ServerServicesCheck, sys.argv)
