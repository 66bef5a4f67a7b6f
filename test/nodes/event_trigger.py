#!/usr/bin/env python3
"""event_trigger: simulated events of the E2Map scenarios on the kinematic base.

The actors of a scenario (config/scenarios/*.yaml, e.g. the danger sign of Kim et al. 2024,
Sec. IV) are not in the map. This node watches the robot pose (tf map_frame -> robot_frame)
and publishes one e2map_msgs/Event on ~event_topic when the robot centre comes closer than
an actor's trigger distance (0.7 m for the danger sign, the authors' value). Each actor
fires once per episode (latch "once", re-armed by ~reset) or again after a cooldown.
The planner learns about the actor only through the emotion update of the reflection that
follows; the actor is drawn for rviz on ~markers (visualization_msgs/MarkerArray).

The trigger rule and the scenario parsing are ROS-free (test/python/e2map_sim_events.py).
Parameters, topics and services: test/README.md.
"""

import math
import os
import sys
import threading

import rospy
import tf2_ros
from e2map_msgs.msg import Event
from nav_msgs.msg import Odometry
from std_msgs.msg import String
from std_srvs.srv import Trigger, TriggerResponse
from visualization_msgs.msg import Marker, MarkerArray

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "python"))
from e2map_sim_events import EventTrigger, ScenarioError, actor_from_dict, load_scenario


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


class EventTriggerNode(object):
    def __init__(self):
        scenario_path = rospy.get_param("~scenario", "")
        actors_param = rospy.get_param("~actors", None)
        self.map_frame = rospy.get_param("~map_frame", "map")
        self.robot_frame = rospy.get_param("~robot_frame", "base_link")
        self.rate = float(rospy.get_param("~rate", 20.0))
        self.enabled = bool(rospy.get_param("~enabled", True))
        latch = rospy.get_param("~latch", "")
        cooldown = rospy.get_param("~cooldown", None)
        if scenario_path:
            scenario = load_scenario(scenario_path)
            actors = scenario.actors
            latch = latch or scenario.latch
            cooldown = scenario.cooldown if cooldown is None else cooldown
        elif actors_param:
            actors = [actor_from_dict(a, i) for i, a in enumerate(actors_param)]
        else:
            raise ScenarioError("set ~scenario (a scenario YAML) or ~actors (a list)")
        if not self.rate > 0.0:
            raise ScenarioError("~rate must be > 0, got %r" % self.rate)
        self.trigger = EventTrigger(actors, latch or "once", 5.0 if cooldown is None else float(cooldown))
        self.lock = threading.Lock()
        self.speed = float("nan")
        self.tf_buffer = tf2_ros.Buffer()
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.event_pub = rospy.Publisher(rospy.get_param("~event_topic", "/e2map/event"), Event, queue_size=10)
        self.marker_pub = rospy.Publisher("~markers", MarkerArray, queue_size=1, latch=True)
        self.status_pub = rospy.Publisher("~status", String, queue_size=10, latch=True)
        rospy.Subscriber(rospy.get_param("~odom_topic", "/odom"), Odometry, self.on_odom, queue_size=5)
        rospy.Service("~reset", Trigger, self.on_reset)
        rospy.Service("~enable", Trigger, lambda _r: self.set_enabled(True))
        rospy.Service("~disable", Trigger, lambda _r: self.set_enabled(False))
        self.publish_markers()
        rospy.loginfo(
            "event_trigger: %d actor(s) %s, latch %s, %s",
            len(actors),
            ", ".join("%s at (%.2f, %.2f) < %.2f m" % (a.name, a.x, a.y, a.trigger_distance) for a in actors),
            self.trigger.latch,
            "enabled" if self.enabled else "disabled",
        )

    def on_odom(self, msg):
        t = msg.twist.twist
        with self.lock:
            self.speed = math.hypot(t.linear.x, t.linear.y)

    def set_enabled(self, on):
        with self.lock:
            self.enabled = on
        return TriggerResponse(success=True, message="enabled" if on else "disabled")

    def on_reset(self, _req):
        with self.lock:
            count = self.trigger.count
            self.trigger.reset()
        self.publish_markers()
        rospy.loginfo("event_trigger: reset (%d event(s) before)", count)
        return TriggerResponse(
            success=True,
            message="re-armed %d actor(s); %d event(s) before the reset" % (len(self.trigger.actors), count),
        )

    def _actor_marker(self, stamp, ns, i, marker_type, actor, z):
        """A Marker to ADD in the map frame at the actor's position, height z [m], no rotation."""
        m = Marker()
        m.header.frame_id = self.map_frame
        m.header.stamp = stamp
        m.ns = ns
        m.id = i
        m.type = marker_type
        m.action = Marker.ADD
        m.pose.position.x = actor.x
        m.pose.position.y = actor.y
        m.pose.position.z = z
        m.pose.orientation.w = 1.0
        return m

    def publish_markers(self):
        arr = MarkerArray()
        now = rospy.Time.now()
        for i, a in enumerate(self.trigger.actors):
            fired = self.trigger.fired.get(a.name) is not None
            body = self._actor_marker(now, "actors", i, Marker.CYLINDER, a, 0.25)
            body.scale.x = body.scale.y = max(2.0 * a.radius, 0.05)
            body.scale.z = 0.5
            body.color.r, body.color.g, body.color.b, body.color.a = (1.0, 0.75, 0.0, 1.0)
            ring = self._actor_marker(now, "trigger_distance", i, Marker.CYLINDER, a, 0.01)
            ring.scale.x = ring.scale.y = 2.0 * a.trigger_distance
            ring.scale.z = 0.02
            ring.color.r, ring.color.g, ring.color.b, ring.color.a = (
                (1.0, 0.1, 0.1, 0.35) if fired else (1.0, 0.75, 0.0, 0.2)
            )
            text = self._actor_marker(now, "labels", i, Marker.TEXT_VIEW_FACING, a, 0.7)
            text.scale.z = 0.2
            text.color.r = text.color.g = text.color.b = text.color.a = 1.0
            text.text = a.label
            arr.markers += [body, ring, text]
        self.marker_pub.publish(arr)

    def robot_pose(self):
        try:
            tr = self.tf_buffer.lookup_transform(self.map_frame, self.robot_frame, rospy.Time(0))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
            return None
        p = tr.transform.translation
        return tr.header.stamp, p.x, p.y, yaw_of(tr.transform.rotation)

    def step(self):
        pose = self.robot_pose()
        if pose is None:
            return
        stamp, x, y, yaw = pose
        if stamp.is_zero():
            stamp = rospy.Time.now()
        with self.lock:
            if not self.enabled:
                return
            firings = self.trigger.update(stamp.to_sec(), x, y, yaw, self.speed)
        for f in firings:
            self.publish_event(stamp, f)
        if firings:
            self.publish_markers()

    def publish_event(self, stamp, f):
        ev = Event()
        ev.header.stamp = stamp
        ev.header.frame_id = self.map_frame
        ev.robot_pose.header = ev.header
        ev.robot_pose.pose.position.x = f.x
        ev.robot_pose.pose.position.y = f.y
        ev.robot_pose.pose.orientation.z = math.sin(0.5 * f.yaw)
        ev.robot_pose.pose.orientation.w = math.cos(0.5 * f.yaw)
        ev.event_type = f.actor.event_type
        ev.object = f.actor.label
        ev.object_position.x = f.actor.x
        ev.object_position.y = f.actor.y
        ev.distance = f.distance
        ev.robot_speed = f.speed
        ev.object_speed = float("nan")
        ev.source = rospy.get_name()
        self.event_pub.publish(ev)
        self.status_pub.publish(
            String(
                data="%s %s at %.2f m, robot (%.2f, %.2f)" % (f.actor.event_type, f.actor.name, f.distance, f.x, f.y)
            )
        )
        rospy.logwarn(
            "event_trigger: %s (%s) at %.3f m, robot at (%.2f, %.2f), speed %.2f m/s",
            f.actor.event_type,
            f.actor.label,
            f.distance,
            f.x,
            f.y,
            f.speed,
        )

    def run(self):
        rate = rospy.Rate(self.rate)
        while not rospy.is_shutdown():
            self.step()
            try:
                rate.sleep()
            except rospy.ROSInterruptException:
                break


def main():
    rospy.init_node("event_trigger")
    try:
        node = EventTriggerNode()
    except ScenarioError as exc:
        rospy.logfatal("event_trigger: %s", exc)
        sys.exit(1)
    node.run()


if __name__ == "__main__":
    main()
