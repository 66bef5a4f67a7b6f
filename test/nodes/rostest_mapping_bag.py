#!/usr/bin/env python3
"""rostest: the simulator's mapping bag, played with --clock into the live map builder node,
gives an E2Map that matches the world it was recorded in (config/worlds/room.yaml).

  * occupancy: IoU >= ~min_iou (0.7) between the mapped occupied cells and the world's
    footprints (walls and objects, rasterised here from the world's ground truth);
  * grounding: `python3 -m e2map_llm_bridge.cli ground --map <saved map> <word>` puts the
    cluster centroid of every object label within ~max_centre_error (0.5 m) of the true
    centre of an object of that label, and the synonyms fridge, couch, television,
    bookshelf and painting land on the same objects as their labels.

The bag is made by the simulator (e2map_sim.record_mapping) when ~bag does not exist yet.
Parameters: ~bag, ~world, ~min_iou, ~max_centre_error, ~play_rate.
"""

import json
import math
import os
import subprocess
import sys
import tempfile
import time
import unittest

import numpy as np
import rospy
import rostest
from e2map_msgs.srv import SaveMap
from std_msgs.msg import UInt32

HERE = os.path.dirname(os.path.realpath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "test", "src"))
sys.path.insert(0, os.path.join(ROOT, "e2map_llm_bridge", "src"))

#: label -> the synonyms that must ground to the same objects
SYNONYMS = {"refrigerator": "fridge", "sofa": "couch", "tv": "television", "shelf": "bookshelf", "picture": "painting"}
NOT_OBJECTS = {"wall", "floor", "door", "counter"}  # structure: checked by the IoU, not grounded by name


def footprint_raster(ground_truth, resolution, width, height):
    import cv2

    occ = np.zeros((height, width), np.uint8)
    for obj in ground_truth["objects"]:
        poly = np.asarray(obj["footprint"], np.float64) / resolution - 0.5
        cv2.fillPoly(occ, [np.round(poly).astype(np.int32)], 1)
    return occ.astype(bool)


class MappingBagTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_mapping_bag")
        cls.world_path = rospy.get_param("~world")
        cls.bag = rospy.get_param("~bag")
        from e2map_sim import load_world

        cls.world = load_world(cls.world_path)
        cls.truth = cls.world.ground_truth()
        if not os.path.isfile(cls.bag):
            from e2map_sim import record_mapping

            os.makedirs(os.path.dirname(cls.bag) or ".", exist_ok=True)
            rospy.loginfo("recording the mapping bag %s", cls.bag)
            assert record_mapping.main(["--world", cls.world_path, "--out", cls.bag]) in (0, None)
        cls.frames = 0
        rospy.Subscriber("/map_builder/frames", UInt32, cls._on_frames)
        rospy.wait_for_service("/map_builder/save", timeout=60)
        rate = str(rospy.get_param("~play_rate", 4.0))
        play = subprocess.run(["rosbag", "play", "--clock", "-q", "-r", rate, cls.bag], timeout=600)
        assert play.returncode == 0, "rosbag play failed"
        last, still = -1, 0
        while still < 3:  # until the builder has taken every queued frame
            time.sleep(1.0)
            still = still + 1 if cls.frames == last else 0
            last = cls.frames
        cls.out = tempfile.mkdtemp(prefix="e2map_mapping_")
        res = rospy.ServiceProxy("/map_builder/save", SaveMap)(cls.out)
        assert res.success, res.message
        from e2map_llm_bridge.e2map_io import load_e2map

        cls.map = load_e2map(cls.out)

    @classmethod
    def _on_frames(cls, msg):
        cls.frames = msg.data

    def test_occupancy_matches_the_world(self):
        m = self.map
        truth = footprint_raster(self.truth, m.resolution, m.width, m.height)
        mapped = m.occupancy == 100
        iou = (truth & mapped).sum() / float((truth | mapped).sum())
        rospy.loginfo("mapping: %d frames, occupancy IoU %.3f", self.frames, iou)
        self.assertGreaterEqual(iou, float(rospy.get_param("~min_iou", 0.7)))

    def _ground(self, words):
        # the stack's venv python (onnxruntime for the text encoder), as a user runs the CLI
        venv = os.environ.get("VIRTUAL_ENV") or os.path.join(ROOT, ".venv")
        python = os.path.join(venv, "bin", "python3")
        cmd = [python if os.path.exists(python) else sys.executable, "-m", "e2map_llm_bridge.cli", "ground"]
        res = subprocess.run(cmd + ["--map", self.out] + words, capture_output=True, text=True, timeout=180)
        self.assertEqual(res.returncode, 0, res.stderr)
        return json.loads(res.stdout)

    def test_every_object_and_its_synonyms_ground_on_it(self):
        objects = [o for o in self.truth["objects"] if o["label"] not in NOT_OBJECTS]
        labels = sorted({o["label"] for o in objects})
        words = labels + [SYNONYMS[lbl] for lbl in labels if lbl in SYNONYMS]
        out = self._ground(words)
        limit = float(rospy.get_param("~max_centre_error", 0.5))
        for word in words:
            label = next((lbl for lbl, syn in SYNONYMS.items() if syn == word), word)
            got = out[word]
            self.assertIn("centroid", got, "%s: %s" % (word, got))
            err = min(math.dist(got["centroid"], o["centre"]) for o in objects if o["label"] == label)
            rospy.loginfo("ground %-12s -> (%.2f, %.2f), %.2f m from a %s", word, *got["centroid"], err, label)
            self.assertLessEqual(err, limit, "%s grounded %.2f m from the nearest %s" % (word, err, label))


if __name__ == "__main__":
    rostest.rosrun("e2map_tests", "mapping_bag", MappingBagTest)
