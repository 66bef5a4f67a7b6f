#!/usr/bin/env python3
"""Rostest of the e2map_navigation node on the kinematic base in the sample room
(launched by test/navigation.test through launch/navigation.launch with the real config).

Checks what a move_base user relies on: a goal sent through actionlib is reached within
the 0.3 m tolerance; ~make_plan returns a path from the start to the goal; cancel stops the
robot with PREEMPTED; an unreachable goal ends ABORTED with a message (not a hang); a new
goal preempts the current one and is reached.

The cases do not depend on each other's order: each starts with no active goal and the robot
at rest, and the goals that must make the robot move are chosen far from where it stands.
"""

import math
import sys
import unittest

import actionlib
import rospy
import rostest
import tf2_ros
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseStamped
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import Odometry
from nav_msgs.srv import GetPlan

PKG = "e2map_tests"


def pose(x, y, yaw=0.0, frame="map"):
    p = PoseStamped()
    p.header.frame_id = frame
    p.pose.position.x = x
    p.pose.position.y = y
    p.pose.orientation.z = math.sin(0.5 * yaw)
    p.pose.orientation.w = math.cos(0.5 * yaw)
    return p


class NavigationTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_navigation")
        cls.tf_buffer = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        cls.client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        if not cls.client.wait_for_server(rospy.Duration(30.0)):
            raise RuntimeError("move_base action server did not come up")
        rospy.wait_for_service("/e2map_navigation/make_plan", 30.0)
        cls.make_plan = rospy.ServiceProxy("/e2map_navigation/make_plan", GetPlan)
        cls.odom = None
        rospy.Subscriber("/odom", Odometry, cls.on_odom, queue_size=1)
        # Wait until the costmap holds the map: make_plan answers with a path.
        deadline = rospy.Time.now() + rospy.Duration(30.0)
        while rospy.Time.now() < deadline and not rospy.is_shutdown():
            if cls.make_plan(pose(1.0, 1.5), pose(2.0, 1.5), 0.0).plan.poses:
                break
            rospy.sleep(0.2)

    @classmethod
    def on_odom(cls, msg):
        cls.odom = msg

    def setUp(self):
        # No goal left over from another case, the robot at rest. Cancel only a goal that is
        # still pending or active: a cancel-all that reached the server after this case's own
        # goal (cancel and goal travel on different topics) would cancel that goal too.
        if self.client.get_state() in (GoalStatus.PENDING, GoalStatus.ACTIVE):
            self.client.cancel_all_goals()
            self.client.wait_for_result(rospy.Duration(5.0))
            rospy.sleep(0.5)  # let the cancel be handled before the case sends its goal
        deadline = rospy.Time.now() + rospy.Duration(5.0)
        while rospy.Time.now() < deadline and not rospy.is_shutdown():
            t = self.odom.twist.twist if self.odom else None
            if t is not None and abs(t.linear.x) + abs(t.angular.z) < 1e-9:
                break
            rospy.sleep(0.1)

    def far_goal(self):
        """The one of a few free places in the room farthest from the robot."""
        x, y = self.robot_xy()
        return max(((1.0, 6.0), (6.5, 2.0), (1.0, 1.5), (6.5, 6.5)), key=lambda g: math.hypot(g[0] - x, g[1] - y))

    def robot_xy(self):
        t = self.tf_buffer.lookup_transform("map", "base_link", rospy.Time(0), rospy.Duration(2.0))
        return t.transform.translation.x, t.transform.translation.y

    def send(self, x, y, yaw=0.0):
        goal = MoveBaseGoal()
        goal.target_pose = pose(x, y, yaw)
        goal.target_pose.header.stamp = rospy.Time.now()
        self.client.send_goal(goal)

    def test_1_make_plan_returns_a_path(self):
        res = self.make_plan(pose(1.0, 1.5), pose(6.5, 2.0), 0.0)
        poses = res.plan.poses
        self.assertGreater(len(poses), 10)
        self.assertEqual(res.plan.header.frame_id, "map")
        self.assertAlmostEqual(poses[0].pose.position.x, 1.0, places=6)
        self.assertAlmostEqual(poses[0].pose.position.y, 1.5, places=6)
        self.assertAlmostEqual(poses[-1].pose.position.x, 6.5, places=6)
        self.assertAlmostEqual(poses[-1].pose.position.y, 2.0, places=6)
        length = sum(
            math.hypot(b.pose.position.x - a.pose.position.x, b.pose.position.y - a.pose.position.y)
            for a, b in zip(poses, poses[1:])
        )
        straight = math.hypot(5.5, 0.5)
        self.assertGreaterEqual(length, straight - 1e-6)
        self.assertLess(length, 1.3 * straight)
        # Consecutive poses are grid neighbours (<= one diagonal cell apart, plus the exact ends).
        for a, b in zip(poses[1:-2], poses[2:-1]):
            step = math.hypot(b.pose.position.x - a.pose.position.x, b.pose.position.y - a.pose.position.y)
            self.assertLessEqual(step, 0.05 * math.sqrt(2.0) + 1e-6)

    def test_2_goal_is_reached_within_tolerance(self):
        self.send(6.5, 2.0)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(40.0)), "no result within 40 s")
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED, self.client.get_goal_status_text())
        self.assertIn("goal reached", self.client.get_goal_status_text())
        rospy.sleep(0.5)  # the robot has stopped: the pose stays where the goal was declared reached
        x, y = self.robot_xy()
        self.assertLessEqual(math.hypot(x - 6.5, y - 2.0), 0.3 + 0.02)
        self.assertLess(abs(self.odom.twist.twist.linear.x), 1e-9)
        self.assertLess(abs(self.odom.twist.twist.angular.z), 1e-9)

    def test_3_cancel_stops_the_robot(self):
        self.send(*self.far_goal())
        deadline = rospy.Time.now() + rospy.Duration(5.0)
        moving = False
        while rospy.Time.now() < deadline and not moving:
            rospy.sleep(0.1)
            t = self.odom.twist.twist
            moving = abs(t.linear.x) + abs(t.angular.z) > 0.1
        self.assertTrue(moving, "the robot did not start moving")
        rospy.sleep(1.0)
        self.client.cancel_goal()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(5.0)))
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED, self.client.get_goal_status_text())
        rospy.sleep(0.5)
        x2, y2 = self.robot_xy()
        rospy.sleep(1.0)
        x3, y3 = self.robot_xy()
        self.assertLess(math.hypot(x3 - x2, y3 - y2), 1e-6, "the robot still moves after cancel")

    def test_4_unreachable_goal_is_aborted_with_a_message(self):
        # Inside the table (3.2, 4.2): the goal cell is lethal.
        start = rospy.Time.now()
        self.send(3.2, 4.2)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(20.0)), "an unreachable goal hangs")
        self.assertEqual(self.client.get_state(), GoalStatus.ABORTED)
        text = self.client.get_goal_status_text()
        self.assertTrue(text.startswith("INVALID_GOAL: "), text)
        self.assertIn("blocked", text)
        self.assertGreaterEqual((rospy.Time.now() - start).to_sec(), 4.5)  # planner_patience 5 s

    def test_5_goal_outside_the_map_is_aborted(self):
        self.send(20.0, 20.0)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(20.0)))
        self.assertEqual(self.client.get_state(), GoalStatus.ABORTED)
        self.assertTrue(
            self.client.get_goal_status_text().startswith("PLAN_OUT_OF_MAP: "), self.client.get_goal_status_text()
        )

    def test_6_new_goal_preempts_the_current_one(self):
        other = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        self.assertTrue(other.wait_for_server(rospy.Duration(10.0)))
        self.send(*self.far_goal())
        rospy.sleep(1.0)
        goal = MoveBaseGoal()
        goal.target_pose = pose(5.0, 1.5)
        other.send_goal(goal)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(5.0)))
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED, self.client.get_goal_status_text())
        self.assertIn("preempted by a new goal", self.client.get_goal_status_text())
        self.assertTrue(other.wait_for_result(rospy.Duration(40.0)))
        self.assertEqual(other.get_state(), GoalStatus.SUCCEEDED, other.get_goal_status_text())
        x, y = self.robot_xy()
        self.assertLessEqual(math.hypot(x - 5.0, y - 1.5), 0.3 + 0.02)


if __name__ == "__main__":
    rostest.rosrun(PKG, "navigation", NavigationTest, sys.argv)
