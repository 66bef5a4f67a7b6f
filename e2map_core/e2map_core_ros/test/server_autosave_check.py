#!/usr/bin/env python3
"""rostest node: a killed e2map_server restarts with its experience (autosave).

The test starts the server itself (rosrun, node name e2map_server) on the sample room with
~autosave on, applies one event, kills the server with SIGKILL (no chance to save at
shutdown), restarts it on the autosaved E2Map directory and checks that the cost map and
the emotion at the updated place are the updated ones.
"""

import os
import shutil
import signal
import subprocess
import sys
import tempfile
import unittest

import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from server_check_utils import ROOM_YAML, ServerClient

ROBOT = (3.225, 2.45)


def start_server(*params):
    args = ["rosrun", "e2map_core_ros", "e2map_server", "__name:=e2map_server"] + list(params)
    return subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)


def stop(proc, sig):
    if proc.poll() is None:
        os.killpg(proc.pid, sig)
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=5)


class ServerAutosaveCheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("server_autosave_check", anonymous=True)
        cls.tmp = tempfile.mkdtemp(prefix="e2map_server_autosave_")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_killed_server_restarts_with_its_experience(self):
        saved = os.path.join(self.tmp, "room_e2map")
        first = start_server("_map:=" + ROOM_YAML, "_autosave:=true", "_autosave_path:=" + saved)
        try:
            srv = ServerClient()
            initial = list(srv.cost_map().data)
            self.assertFalse(os.path.exists(os.path.join(saved, "e2map.yaml")))
            r = srv.update_at(ROBOT[0], ROBOT[1], 5.0)
            self.assertTrue(r.success, r.message)
            self.assertEqual(r.cells_updated, 7)
            self.assertNotIn("autosave", r.message)  # no autosave error reported
            updated = list(srv.cost_map().data)
            self.assertNotEqual(updated, initial)
            emotion_updated = srv.get_at(ROBOT[0], 2.775).emotion
            self.assertTrue(os.path.isfile(os.path.join(saved, "e2map.yaml")))
        finally:
            stop(first, signal.SIGKILL)

        second = start_server("_map:=" + saved, "_autosave:=true")
        try:
            srv = ServerClient()
            self.assertEqual(list(srv.cost_map().data), updated)
            g = srv.get_at(ROBOT[0], 2.775)
            self.assertTrue(g.success, g.message)
            self.assertAlmostEqual(g.emotion, emotion_updated, places=7)
            # the restarted server autosaves into the directory it was started on
            rr = srv.reset()
            self.assertTrue(rr.success, rr.message)
            self.assertNotIn("autosave", rr.message)
        finally:
            stop(second, signal.SIGINT)

        third = start_server("_map:=" + saved)
        try:
            srv = ServerClient()
            self.assertEqual(list(srv.cost_map().data), initial)
        finally:
            stop(third, signal.SIGINT)

    def test_bad_start_map_exits_with_the_reason(self):
        missing = os.path.join(self.tmp, "no_such_map.yaml")
        proc = subprocess.Popen(
            ["rosrun", "e2map_core_ros", "e2map_server", "__name:=e2map_server_bad", "_map:=" + missing],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )
        try:
            out, _ = proc.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            stop(proc, signal.SIGKILL)
            self.fail("e2map_server kept running on a missing map")
        self.assertEqual(proc.returncode, 1)
        self.assertIn("no_such_map.yaml", out.decode("utf-8", "replace"))


if __name__ == "__main__":
    rostest.rosrun("e2map_core_ros", "server_autosave", ServerAutosaveCheck, sys.argv)
