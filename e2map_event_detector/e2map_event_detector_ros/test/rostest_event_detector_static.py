#!/usr/bin/env python3
"""Rostest of the e2map_event_detector node in the static room
(e2map_event_detector_ros/test/event_detector_static.test): odometry with white noise (the
measured speed the contact rule compares with the command), the robot follows the room's
mapping route and back on its true pose. What a user relies on: not one event while driving
past every mapped wall and object (the static scenario must give none).
"""

import math
import sys
import threading
import time
import unittest

import rospy
import rostest
from e2map_msgs.msg import Event
from e2map_sim import default_world_path, load_world
from e2map_sim.route import ROOM_MAPPING_ROUTE, RouteFollower
from geometry_msgs.msg import Twist
from nav_msgs.msg import OccupancyGrid, Odometry

PKG = "e2map_event_detector_ros"
WALL_TIMEOUT = 150.0


def round_trip(route, start):
    """The route, then its "go" points back to the start along the same segments."""
    points = [start] + [(s[1], s[2]) for s in route if s[0] == "go"]
    return list(route) + [("go", x, y) for x, y in reversed(points[:-1])]


class EventDetectorStaticTest(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.pose = None
        self.events = []
        self.cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=1)
        rospy.Subscriber("/ground_truth/odom", Odometry, self.on_truth, queue_size=10)
        rospy.Subscriber("/e2map/event", Event, self.on_event, queue_size=10)

    def on_truth(self, msg):
        p = msg.pose.pose
        q = p.orientation
        with self.lock:
            self.pose = (p.position.x, p.position.y, math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y**2 + q.z**2)))

    def on_event(self, msg):
        with self.lock:
            self.events.append(msg)

    def test_no_event_over_the_mapping_route(self):
        wall0 = time.time()
        rospy.wait_for_message("/e2map_server/occupancy", OccupancyGrid, timeout=60.0)
        while not rospy.is_shutdown() and self.pose is None:
            self.assertLess(time.time() - wall0, 60.0, "no /ground_truth/odom from the simulator")
            time.sleep(0.05)
        rospy.sleep(2.0)  # the detector's map and first scans
        world = load_world(default_world_path())
        with self.lock:
            start = self.pose[:2]
        follower = RouteFollower(round_trip(ROOM_MAPPING_ROUTE, start), start, world.robot.v_max, world.robot.w_max)
        rate = rospy.Rate(20.0)
        driven, last = 0.0, start
        while not rospy.is_shutdown() and not follower.done():
            self.assertLess(time.time() - wall0, WALL_TIMEOUT, "drive took too long (wall clock)")
            with self.lock:
                pose = self.pose
            driven += math.hypot(pose[0] - last[0], pose[1] - last[1])
            last = pose[:2]
            v, w = follower.command(pose)
            msg = Twist()
            msg.linear.x, msg.angular.z = v, w
            self.cmd.publish(msg)
            rate.sleep()
        self.cmd.publish(Twist())
        rospy.sleep(1.0)
        with self.lock:
            events = list(self.events)
        rospy.loginfo("drove %.1f m; %d event(s)", driven, len(events))
        self.assertGreater(driven, 40.0)
        self.assertEqual(
            [(e.event_type, round(e.object_position.x, 2), round(e.object_position.y, 2)) for e in events], []
        )


if __name__ == "__main__":
    rospy.init_node("rostest_event_detector_static")
    rostest.rosrun(PKG, "rostest_event_detector_static", EventDetectorStaticTest, sys.argv)
