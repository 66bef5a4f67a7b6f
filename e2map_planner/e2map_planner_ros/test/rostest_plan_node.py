#!/usr/bin/env python3
"""Rostest of e2map_plan_node: ~make_plan (nav_msgs/GetPlan) answers with a path from the
start to the goal, an empty plan for a blocked goal, and honours the request's tolerance."""

import math
import sys
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped
from nav_msgs.srv import GetPlan


def pose(x, y):
    p = PoseStamped()
    p.header.frame_id = "map"
    p.pose.position.x = x
    p.pose.position.y = y
    p.pose.orientation.w = 1.0
    return p


def length(poses):
    return sum(
        math.hypot(b.pose.position.x - a.pose.position.x, b.pose.position.y - a.pose.position.y)
        for a, b in zip(poses, poses[1:])
    )


class PlanNodeTest(unittest.TestCase):
    def service(self, node):
        name = "/%s/make_plan" % node
        rospy.wait_for_service(name, 30.0)
        proxy = rospy.ServiceProxy(name, GetPlan)
        deadline = rospy.Time.now() + rospy.Duration(20.0)
        while rospy.Time.now() < deadline and not proxy(pose(1.0, 1.5), pose(2.0, 1.5), 0.0).plan.poses:
            rospy.sleep(0.2)  # the costmap gets its map on the first update
        return proxy

    def check_path(self, node):
        res = self.service(node)(pose(1.0, 1.5), pose(6.5, 6.5), 0.0)
        poses = res.plan.poses
        self.assertGreater(len(poses), 50)
        self.assertEqual(res.plan.header.frame_id, "map")
        self.assertAlmostEqual(poses[0].pose.position.x, 1.0, places=6)
        self.assertAlmostEqual(poses[0].pose.position.y, 1.5, places=6)
        self.assertAlmostEqual(poses[-1].pose.position.x, 6.5, places=6)
        self.assertAlmostEqual(poses[-1].pose.position.y, 6.5, places=6)
        self.assertGreaterEqual(length(poses), math.hypot(5.5, 5.0) - 1e-6)
        return poses

    def test_dstar_plan(self):
        self.check_path("dstar_plan_node")

    def test_ompl_plan(self):
        self.check_path("ompl_plan_node")

    def test_blocked_goal_gives_an_empty_plan_unless_tolerated(self):
        proxy = self.service("dstar_plan_node")
        self.assertEqual(len(proxy(pose(1.0, 1.5), pose(3.2, 4.2), 0.0).plan.poses), 0)
        poses = proxy(pose(1.0, 1.5), pose(3.2, 4.2), 1.0).plan.poses
        self.assertGreater(len(poses), 0)
        end = poses[-1].pose.position
        self.assertLessEqual(math.hypot(end.x - 3.2, end.y - 4.2), 1.0)

    def test_start_without_frame_and_no_robot_gives_an_empty_plan(self):
        proxy = self.service("dstar_plan_node")
        start = pose(1.0, 1.5)
        start.header.frame_id = ""
        self.assertEqual(len(proxy(start, pose(2.0, 1.5), 0.0).plan.poses), 0)


if __name__ == "__main__":
    rospy.init_node("rostest_plan_node")
    rostest.rosrun("e2map_planner_ros", "plan_node", PlanNodeTest, sys.argv)
