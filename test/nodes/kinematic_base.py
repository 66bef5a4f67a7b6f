#!/usr/bin/env python3
"""Kinematic base: a test double for a mobile robot (no physics, no collisions).

Integrates the last /cmd_vel (geometry_msgs/Twist, body frame) into a planar pose in the
odom frame at a fixed rate and publishes nav_msgs/Odometry on /odom plus the tf
odom -> base_link (REP 105). Diff-drive ignores linear.y; omni uses it.

Parameters (private):
  ~x, ~y, ~yaw      start pose in the odom frame [m, m, rad] (default 0, 0, 0)
  ~model            "diff" or "omni" (default diff)
  ~rate             integration and publishing rate [Hz] (default 50)
  ~cmd_timeout      a command older than this is treated as zero [s] (default 0.5)
  ~max_linear       |v| limit applied to commands [m/s] (default 2.0)
  ~max_angular      |w| limit applied to commands [rad/s] (default 4.0)
  ~odom_frame, ~base_frame   frame ids (default odom, base_link)
"""

import math
import threading

import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped, Twist
from nav_msgs.msg import Odometry


def clamp(value, limit):
    """Clamps value into [-limit, limit]; NaN becomes 0."""
    if value != value:  # NaN
        return 0.0
    return max(-limit, min(limit, value))


class KinematicBase:
    """Integrates velocity commands into odometry and tf."""

    def __init__(self):
        self.x = float(rospy.get_param("~x", 0.0))
        self.y = float(rospy.get_param("~y", 0.0))
        self.yaw = float(rospy.get_param("~yaw", 0.0))
        self.model = rospy.get_param("~model", "diff")
        if self.model not in ("diff", "omni"):
            rospy.logerr("kinematic_base: ~model must be diff or omni, got %r; using diff", self.model)
            self.model = "diff"
        self.rate = float(rospy.get_param("~rate", 50.0))
        if not self.rate > 0.0:
            rospy.logerr("kinematic_base: ~rate must be > 0; using 50 Hz")
            self.rate = 50.0
        self.cmd_timeout = rospy.Duration(float(rospy.get_param("~cmd_timeout", 0.5)))
        self.max_linear = float(rospy.get_param("~max_linear", 2.0))
        self.max_angular = float(rospy.get_param("~max_angular", 4.0))
        self.odom_frame = rospy.get_param("~odom_frame", "odom")
        self.base_frame = rospy.get_param("~base_frame", "base_link")
        self.lock = threading.Lock()
        self.cmd = Twist()
        self.cmd_stamp = rospy.Time(0)
        self.broadcaster = tf2_ros.TransformBroadcaster()
        self.odom_pub = rospy.Publisher("odom", Odometry, queue_size=10)
        rospy.Subscriber("cmd_vel", Twist, self.on_cmd, queue_size=1)
        self.last = None

    def on_cmd(self, msg):
        """Stores the newest command (limits applied) and its arrival time."""
        cmd = Twist()
        cmd.linear.x = clamp(msg.linear.x, self.max_linear)
        cmd.linear.y = clamp(msg.linear.y, self.max_linear) if self.model == "omni" else 0.0
        cmd.angular.z = clamp(msg.angular.z, self.max_angular)
        with self.lock:
            self.cmd = cmd
            self.cmd_stamp = rospy.Time.now()

    def step(self, now):
        """Advances the pose by the time since the previous step and publishes it."""
        if self.last is None or now < self.last:
            self.last = now
        dt = (now - self.last).to_sec()
        self.last = now
        with self.lock:
            cmd = self.cmd if now - self.cmd_stamp <= self.cmd_timeout else Twist()
        vx, vy, wz = cmd.linear.x, cmd.linear.y, cmd.angular.z
        # Exact integration over dt for a constant twist (midpoint heading is accurate enough
        # at 50 Hz and keeps the omni case simple).
        mid = self.yaw + 0.5 * wz * dt
        self.x += (vx * math.cos(mid) - vy * math.sin(mid)) * dt
        self.y += (vx * math.sin(mid) + vy * math.cos(mid)) * dt
        self.yaw = math.atan2(math.sin(self.yaw + wz * dt), math.cos(self.yaw + wz * dt))
        qz, qw = math.sin(0.5 * self.yaw), math.cos(0.5 * self.yaw)

        tf = TransformStamped()
        tf.header.stamp = now
        tf.header.frame_id = self.odom_frame
        tf.child_frame_id = self.base_frame
        tf.transform.translation.x = self.x
        tf.transform.translation.y = self.y
        tf.transform.rotation.z = qz
        tf.transform.rotation.w = qw
        self.broadcaster.sendTransform(tf)

        odom = Odometry()
        odom.header.stamp = now
        odom.header.frame_id = self.odom_frame
        odom.child_frame_id = self.base_frame
        odom.pose.pose.position.x = self.x
        odom.pose.pose.position.y = self.y
        odom.pose.pose.orientation.z = qz
        odom.pose.pose.orientation.w = qw
        odom.twist.twist = cmd
        self.odom_pub.publish(odom)

    def run(self):
        """Steps at ~rate until shutdown."""
        rate = rospy.Rate(self.rate)
        while not rospy.is_shutdown():
            self.step(rospy.Time.now())
            try:
                rate.sleep()
            except rospy.ROSInterruptException:
                break


if __name__ == "__main__":
    rospy.init_node("kinematic_base")
    KinematicBase().run()
