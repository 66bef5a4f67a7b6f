#!/usr/bin/env python3
"""rostest node: e2map_navigation recovers from, or aborts with the reason on, a sudden obstacle.

A laser scan (frame base_link) puts an obstacle ring 0.35 m around the kinematic base, so no
path leaves the robot. With the ring kept up, the goal must abort (ABORTED) naming the
planner's reason and the recovery behaviours that ran (clear_costmap, rotate, back_up).
With the ring gone (its marks stay in the obstacle layer: nothing clears them but a scan),
the next goal must succeed after the clear_costmap recovery removed them.
"""

import math
import sys
import threading
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import LaserScan


def goal_at(x, y):
    g = MoveBaseGoal()
    g.target_pose.header.frame_id = "map"
    g.target_pose.header.stamp = rospy.Time.now()
    g.target_pose.pose.position.x, g.target_pose.pose.position.y = x, y
    g.target_pose.pose.orientation.w = 1.0
    return g


class Ring(object):
    """Publishes the obstacle ring on /scan while `on`."""

    def __init__(self):
        self.pub = rospy.Publisher("/scan", LaserScan, queue_size=2)
        self.on = False
        self.timer = rospy.Timer(rospy.Duration(0.1), self.publish)

    def publish(self, _event):
        if not self.on:
            return
        s = LaserScan()
        s.header.frame_id, s.header.stamp = "base_link", rospy.Time.now()
        s.angle_min, s.angle_max = -math.pi, math.pi
        s.angle_increment = 2 * math.pi / 360
        s.range_min, s.range_max = 0.05, 4.0
        s.ranges = [0.35] * 361
        self.pub.publish(s)


class NavigationRecoveryCheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("navigation_recovery_check")
        cls.client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        if not cls.client.wait_for_server(rospy.Duration(60.0)):
            raise RuntimeError("no move_base action server")
        cls.ring = Ring()
        cls.logs = []
        cls.lock = threading.Lock()
        rospy.Subscriber("/rosout", Log, cls.on_log, queue_size=100)

    @classmethod
    def on_log(cls, msg):
        if "recovery" in msg.msg:
            with cls.lock:
                cls.logs.append(msg.msg)

    def run_goal(self, x, y, timeout=90.0):
        self.client.send_goal(goal_at(x, y))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(timeout)), "no result")
        return self.client.get_state(), self.client.get_goal_status_text()

    def test_1_boxed_in_aborts_with_the_reason_after_the_recoveries(self):
        self.ring.on = True
        rospy.sleep(1.5)
        state, text = self.run_goal(3.0, 1.5)
        self.assertEqual(state, GoalStatus.ABORTED, text)
        self.assertTrue(text.split(":")[0] in ("NO_PATH_FOUND", "INVALID_START", "ROBOT_STUCK", "NO_VALID_CMD"), text)
        self.assertIn("after 3 recovery behaviours", text)
        with self.lock:
            ran = " ".join(self.logs)
        for name in ("clear_costmap", "rotate", "back_up"):
            self.assertIn(name, ran)

    def test_2_cleared_obstacle_lets_the_goal_succeed(self):
        self.ring.on = True
        rospy.sleep(1.0)
        self.ring.on = False  # gone, but its marks stay until a recovery clears them
        with self.lock:
            del self.logs[:]
        state, text = self.run_goal(2.5, 1.5)
        self.assertEqual(state, GoalStatus.SUCCEEDED, text)
        with self.lock:
            ran = " ".join(self.logs)
        self.assertIn("clear_costmap", ran)


if __name__ == "__main__":
    rostest.rosrun("e2map_planner_ros", "navigation_recovery", NavigationRecoveryCheck, sys.argv)
