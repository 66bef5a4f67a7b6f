#!/usr/bin/env python3
"""rostest: the goal_selector node with ~method lm_nav answers ~select_goals with the poses of
the best-matching graph nodes, in the plan's order, in the same response format (the
instruction node drives them unchanged)."""

import unittest

import rospy
import rostest
from e2map_llm_bridge_ros.msg_convert import yaw_of
from e2map_msgs.srv import SelectGoals

from e2map_llm_bridge.topo_graph import load_graph


class TestGoalSelectorLmNav(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_goal_selector_lm_nav")
        rospy.wait_for_service("/goal_selector/select_goals", timeout=40.0)
        cls.select = rospy.ServiceProxy("/goal_selector/select_goals", SelectGoals)
        cls.nodes = load_graph(rospy.get_param("/goal_selector/graph")).nodes

    def assert_at_node(self, goal, k):
        node = self.nodes[k]
        p = goal.pose.pose
        self.assertEqual(goal.pose.header.frame_id, "map")
        self.assertAlmostEqual(p.position.x, node["x"], places=4)
        self.assertAlmostEqual(p.position.y, node["y"], places=4)
        self.assertAlmostEqual(yaw_of(p.orientation), node["yaw"], places=4)

    def test_goals_are_node_poses_in_the_plans_order(self):
        resp = self.select(instruction="go to the plant, then go to the right side of the sofa, then go to the table")
        self.assertTrue(resp.success, resp.message)
        self.assertEqual(resp.code, 'go_to("plant")\ngo_right_of("sofa")\ngo_to("table")')
        self.assertEqual([g.api for g in resp.goals], ["go_to", "go_right_of", "go_to"])
        for goal, k in zip(resp.goals, (3, 0, 1)):
            self.assert_at_node(goal, k)
            self.assertEqual(len(goal.object_centroids), 1)
            self.assertAlmostEqual(goal.object_centroids[0].x, self.nodes[k]["x"], places=4)

    def test_between_goes_to_a_node_of_one_of_the_two(self):
        resp = self.select(instruction="go between the table and the refrigerator")
        self.assertTrue(resp.success, resp.message)
        (goal,) = resp.goals
        self.assertEqual(list(goal.objects), ["table", "refrigerator"])
        self.assertEqual(len(goal.object_centroids), 2)
        xs = (self.nodes[1]["x"], self.nodes[2]["x"])
        self.assertIn(round(goal.pose.pose.position.x, 4), xs)

    def test_bad_requests(self):
        empty = self.select(instruction="   ")
        self.assertFalse(empty.success)
        self.assertIn("empty instruction", empty.message)
        self.assertTrue(self.select(instruction="go to the sofa").success)


if __name__ == "__main__":
    rostest.rosrun("e2map_llm_bridge", "goal_selector_lm_nav", TestGoalSelectorLmNav)
