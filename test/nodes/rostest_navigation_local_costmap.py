#!/usr/bin/env python3
"""Rostest of the navigation node's local costmap (test/navigation_local_costmap.test).

A wall that is not in the static map stands across the straight way from the robot (1.0, 1.5)
to the goal (3.5, 1.5); this node plays a laser on base_link that sees it. What must show:
the local costmap (rolling window, obstacle + inflation) has the wall and the global costmap
has not, so the global plan runs through the wall; the MPPI controller reads the local costmap
(controller_costmap: local), drives toward the wall and never touches it.
"""

import math
import sys
import threading
import unittest

import actionlib
import rospy
import rostest
import tf2_ros
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import OccupancyGrid, Path
from sensor_msgs.msg import LaserScan
from std_srvs.srv import Empty

PKG = "e2map_tests"
WALL_X = 2.2  # m, the wall is the segment x = 2.2, y in [1.2, 1.8] of the map frame
WALL_Y = (1.2, 1.8)
ROBOT_RADIUS = 0.18  # m, config/costmap.yaml


def wall_distance(x, y):
    """Distance from (x, y) to the wall segment (m)."""
    cy = min(max(y, WALL_Y[0]), WALL_Y[1])
    return math.hypot(x - WALL_X, y - cy)


def cell_value(grid, x, y):
    """The OccupancyGrid value at the world point (x, y), None outside the grid."""
    info = grid.info
    ix = int(math.floor((x - info.origin.position.x) / info.resolution))
    iy = int(math.floor((y - info.origin.position.y) / info.resolution))
    if not (0 <= ix < info.width and 0 <= iy < info.height):
        return None
    return grid.data[iy * info.width + ix]


class LocalCostmapTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_navigation_local_costmap")
        cls.tf_buffer = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        cls.grids = {}
        cls.plan = None
        rospy.Subscriber("/e2map_navigation/local_costmap/costmap", OccupancyGrid, cls.on_grid, "local")
        rospy.Subscriber("/e2map_navigation/costmap/costmap", OccupancyGrid, cls.on_grid, "global")
        rospy.Subscriber("/e2map_navigation/global_plan", Path, cls.on_plan)
        cls.scan_pub = rospy.Publisher("/scan", LaserScan, queue_size=5)
        cls.client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        if not cls.client.wait_for_server(rospy.Duration(30.0)):
            raise RuntimeError("move_base action server did not come up")
        cls.laser_on = True
        cls.laser = threading.Thread(target=cls.laser_loop, daemon=True)
        cls.laser.start()

    @classmethod
    def on_grid(cls, msg, which):
        cls.grids[which] = msg

    @classmethod
    def on_plan(cls, msg):
        cls.plan = msg

    @classmethod
    def robot_pose(cls):
        t = cls.tf_buffer.lookup_transform("map", "base_link", rospy.Time(0), rospy.Duration(1.0))
        q = t.transform.rotation
        yaw = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
        return t.transform.translation.x, t.transform.translation.y, yaw

    @classmethod
    def laser_loop(cls):
        """A 180 degree laser on base_link at 10 Hz that sees only the wall."""
        rate = rospy.Rate(10.0)
        while not rospy.is_shutdown():
            if not cls.laser_on:
                rate.sleep()
                continue
            try:
                x, y, yaw = cls.robot_pose()
            except tf2_ros.TransformException:
                rate.sleep()
                continue
            scan = LaserScan()
            scan.header.frame_id = "base_link"
            scan.header.stamp = rospy.Time.now()
            scan.angle_min = -math.pi / 2.0
            scan.angle_increment = math.pi / 180.0
            scan.angle_max = scan.angle_min + 180 * scan.angle_increment
            scan.range_min = 0.05
            scan.range_max = 4.0
            for i in range(181):
                a = yaw + scan.angle_min + i * scan.angle_increment
                r = float("inf")
                if math.cos(a) > 1e-6:
                    t = (WALL_X - x) / math.cos(a)
                    hit_y = y + t * math.sin(a)
                    if 0.0 < t < scan.range_max and WALL_Y[0] <= hit_y <= WALL_Y[1]:
                        r = t
                scan.ranges.append(r)
            cls.scan_pub.publish(scan)
            rate.sleep()

    def wait_for(self, condition, timeout):
        deadline = rospy.Time.now() + rospy.Duration(timeout)
        while rospy.Time.now() < deadline and not rospy.is_shutdown():
            if condition():
                return True
            rospy.sleep(0.1)
        return condition()

    def test_1_only_the_local_costmap_has_the_wall(self):
        def local_has_wall():
            grid = self.grids.get("local")
            return grid is not None and cell_value(grid, WALL_X + 0.025, 1.5) == 100

        self.assertTrue(self.wait_for(local_has_wall, 30.0), "the local costmap never showed the wall")
        self.assertTrue(self.wait_for(lambda: "global" in self.grids, 10.0))
        self.assertLess(cell_value(self.grids["global"], WALL_X + 0.025, 1.5), 99, "the wall is in the global costmap")
        # the local costmap is a rolling window around the robot, 4 m x 4 m
        local = self.grids["local"].info
        self.assertAlmostEqual(local.width * local.resolution, 4.0, places=3)

    def test_2_the_controller_avoids_the_wall_the_plan_runs_through(self):
        goal = MoveBaseGoal()
        goal.target_pose.header.frame_id = "map"
        goal.target_pose.header.stamp = rospy.Time.now()
        goal.target_pose.pose.position.x = 3.5
        goal.target_pose.pose.position.y = 1.5
        goal.target_pose.pose.orientation.w = 1.0
        self.client.send_goal(goal)
        closest = float("inf")
        farthest_x = -float("inf")
        deadline = rospy.Time.now() + rospy.Duration(25.0)
        while rospy.Time.now() < deadline and not rospy.is_shutdown():
            x, y, _ = self.robot_pose()
            closest = min(closest, wall_distance(x, y))
            farthest_x = max(farthest_x, x)
            if self.client.get_state() not in (actionlib.GoalStatus.PENDING, actionlib.GoalStatus.ACTIVE):
                break
            rospy.sleep(0.05)
        self.client.cancel_all_goals()
        self.assertGreater(farthest_x, 1.5, "the robot did not head for the goal")
        self.assertGreater(closest, ROBOT_RADIUS, "the robot touched the wall (closest %.3f m)" % closest)
        # the global plan, made on the global costmap, crosses the wall
        self.assertIsNotNone(self.plan)
        crossing = any(wall_distance(p.pose.position.x, p.pose.position.y) < 0.05 for p in self.plan.poses)
        self.assertTrue(crossing or not self.plan.poses, "the global plan avoided a wall it cannot know")

    def test_3_clear_costmaps_resets_the_layers(self):
        # with the laser off nothing clears the wall from the local costmap, until clear_costmaps
        LocalCostmapTest.laser_on = False
        rospy.sleep(0.5)

        def wall_value():
            grid = self.grids.get("local")
            return None if grid is None else cell_value(grid, WALL_X + 0.025, 1.5)

        self.assertTrue(self.wait_for(lambda: wall_value() == 100, 10.0), "wall not in the local costmap")
        rospy.wait_for_service("/e2map_navigation/clear_costmaps", 10.0)
        rospy.ServiceProxy("/e2map_navigation/clear_costmaps", Empty)()
        self.assertTrue(self.wait_for(lambda: wall_value() not in (100, None), 10.0), "the wall was not cleared")


if __name__ == "__main__":
    rostest.rosrun(PKG, "navigation_local_costmap", LocalCostmapTest, sys.argv)
