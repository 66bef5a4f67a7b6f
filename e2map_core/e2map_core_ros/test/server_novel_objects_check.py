#!/usr/bin/env python3
"""rostest node: update_emotion with object_points under ~novel_objects merge and authors.

merge: the points' cells become a new occupied object with the event's label, the occupancy
is republished with them (the navigation's static layer takes it up), the emotion rises at the
sign, a second event names the label the map now has, and a NaN point is refused with the map
unchanged. authors: the same request changes no occupancy and merges nothing.
"""

import math
import os
import sys
import unittest

import rospy
import rostest
from geometry_msgs.msg import Point, Point32, PoseStamped
from nav_msgs.msg import OccupancyGrid

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from server_check_utils import NS, Recorder, ServerClient, cell_centre

AUTHORS = "/e2map_authors"


def open_spot(grid, clear=10):
    """A free cell (ix, iy) with every cell within `clear` cells free, and the robot cell 6 below."""
    w, h, d = grid.info.width, grid.info.height, grid.data
    for iy in range(clear + 6, h - clear):
        for ix in range(clear, w - clear):
            if all(
                d[(iy + dy) * w + ix + dx] == 0
                for dy in range(-clear - 6, clear + 1)
                for dx in range(-clear, clear + 1)
            ):
                return ix, iy
    raise AssertionError("no open spot in the room map")


def sign_points(ix, iy):
    """Two laser-like points in each cell of a 3 x 2 block at (ix-1..ix+1, iy..iy+1)."""
    out = []
    for y in (iy, iy + 1):
        for x in (ix - 1, ix, ix + 1):
            cx, cy = cell_centre(x, y)
            out += [Point32(x=cx - 0.01, y=cy, z=0.3), Point32(x=cx + 0.01, y=cy + 0.01, z=0.1)]
    return out


def request(srv, robot, points, obj="danger sign", anchor=None):
    pose = PoseStamped()
    pose.header.frame_id = "map"
    pose.pose.position.x, pose.pose.position.y = robot
    pose.pose.orientation.w = 1.0
    a = anchor or Point(x=float("nan"), y=float("nan"), z=0.0)
    return srv.update(robot_pose=pose, score=6.0, object=obj, anchor=a, object_points=points)


class ServerNovelObjectsCheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("server_novel_objects_check", anonymous=True)
        cls.merge = ServerClient()
        cls.authors = ServerClient(ns=AUTHORS)
        cls.grid = cls.merge.occupancy()
        cls.spot = open_spot(cls.grid)

    def cell(self, ix, iy):
        return iy * self.grid.info.width + ix

    def test_1_nan_point_is_refused_and_changes_nothing(self):
        pts = sign_points(*self.spot)
        pts[2].y = float("nan")
        ix, iy = self.spot
        r = request(self.merge, cell_centre(ix, iy - 6), pts)
        self.assertFalse(r.success)
        self.assertIn("invalid_object_point", r.message)
        self.assertEqual(list(self.merge.occupancy().data), list(self.grid.data))

    def test_2_merge_adds_the_sign_and_republishes_the_occupancy(self):
        ix, iy = self.spot
        robot = cell_centre(ix, iy - 6)
        between = cell_centre(ix, iy - 2)
        before = self.merge.get_at(*between).emotion
        rec = Recorder(NS + "/occupancy", OccupancyGrid)
        self.assertTrue(rec.wait_connected())
        rec.wait_count(1)  # the latched grid
        n0 = len(rec.msgs)
        r = request(self.merge, robot, sign_points(ix, iy))
        self.assertTrue(r.success, r.message)
        self.assertIn("merged 6 new cells", r.message)
        self.assertGreater(r.cells_updated, 0)
        self.assertTrue(rec.wait_count(n0 + 1), "no new occupancy after the merge")
        new = rec.msgs[-1].data
        rec.close()
        for y in (iy, iy + 1):
            for x in (ix - 1, ix, ix + 1):
                self.assertEqual(new[self.cell(x, y)], 100)
        changed = [k for k in range(len(new)) if new[k] != self.grid.data[k]]
        self.assertEqual(len(changed), 6)
        self.assertEqual(self.merge.get_at(*cell_centre(ix, iy)).cost, 100)
        self.assertGreater(self.merge.get_at(*between).emotion, before + 1e-4)
        # The label exists now: a second event on it merges nothing and widens the sign further.
        again = request(self.merge, robot, [])
        self.assertTrue(again.success, again.message)
        self.assertNotIn("merged", again.message)
        self.assertGreater(self.merge.get_at(*between).emotion, before + 1e-4)

    def test_3_authors_ignore_the_points_and_the_label(self):
        ix, iy = self.spot
        r = request(self.authors, cell_centre(ix, iy - 6), sign_points(ix, iy))
        self.assertTrue(r.success, r.message)
        self.assertNotIn("merged", r.message)
        self.assertEqual(list(self.authors.occupancy().data), list(self.grid.data))
        self.assertLess(self.authors.get_at(*cell_centre(ix, iy)).cost, 100)
        self.assertTrue(math.isfinite(self.authors.get_at(*cell_centre(ix, iy)).emotion))


if __name__ == "__main__":
    rostest.rosrun("e2map_core_ros", "server_novel_objects", ServerNovelObjectsCheck)
