"""Episode runner of the self-reflection loop (rospy; used by the demo and the system rostest).

Runs the scenario's instruction as episodes on a running stack (launch/demo.launch): for
each episode it re-arms the event trigger, calls /instruction/execute, records the robot
path (tf map -> base_link at ``record_rate``), the events and the reflections until the
instruction node reports a final state, and between episodes drives the robot back to the
scenario's start pose (move_base goal, then a turn in place to the start yaw) with the
event trigger disabled. The map is never reset: it persists across episodes, as in
Kim et al. 2024, Sec. IV. Not a test_*.py file: pytest does not collect it.
"""

import json
import math
import threading
import time

import actionlib
import rospy
import tf2_ros
from actionlib_msgs.msg import GoalStatus
from e2map_msgs.msg import Event, Reflection
from e2map_msgs.srv import GetEmotion, SelectGoals, SelectGoalsRequest
from geometry_msgs.msg import PointStamped, PoseStamped, Twist
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import OccupancyGrid
from std_msgs.msg import String
from std_srvs.srv import Trigger

from e2map_sim_events import min_distance, path_length

FINAL_STATES = ("succeeded", "failed", "ended_by_event", "cancelled")


def _nan_to_none(v):
    v = float(v)
    return v if math.isfinite(v) else None


def event_dict(ev, t0=0.0):
    return {
        "t": ev.header.stamp.to_sec() - t0,
        "event_type": ev.event_type,
        "object": ev.object,
        "robot": [ev.robot_pose.pose.position.x, ev.robot_pose.pose.position.y],
        "object_position": [_nan_to_none(ev.object_position.x), _nan_to_none(ev.object_position.y)],
        "distance": _nan_to_none(ev.distance),
        "robot_speed": _nan_to_none(ev.robot_speed),
        "source": ev.source,
    }


def reflection_dict(r, t0=0.0):
    return {
        "t": r.header.stamp.to_sec() - t0,
        "event": event_dict(r.event, t0),
        "description": r.description,
        "upsetness": int(r.upsetness),
        "guiltiness": int(r.guiltiness),
        "score": float(r.score),
        "upsetness_reason": r.upsetness_reason,
        "guiltiness_reason": r.guiltiness_reason,
        "descriptor_model": r.descriptor_model,
        "evaluator_model": r.evaluator_model,
        "image_files": list(r.image_files),
        "map_updated": bool(r.map_updated),
        "cells_updated": int(r.cells_updated),
        "message": r.message,
    }


class LoopRunner(object):
    """Drives the episodes of one scenario and records them. Call after rospy.init_node."""

    def __init__(self, scenario, record_rate=20.0, map_frame="map", robot_frame="base_link"):
        self.scenario = scenario
        self.map_frame = map_frame
        self.robot_frame = robot_frame
        self.record_rate = float(record_rate)
        self.lock = threading.Lock()
        self.recording = False
        self.path = []
        self.events = []
        self.reflections = []
        self.statuses = []
        self.tf_buffer = tf2_ros.Buffer()
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        rospy.Subscriber("/e2map/event", Event, self._on_event, queue_size=20)
        rospy.Subscriber("/e2map/reflection", Reflection, self._on_reflection, queue_size=20)
        rospy.Subscriber("/instruction/status", String, self._on_status, queue_size=50)
        self.cmd_pub = rospy.Publisher("/cmd_vel", Twist, queue_size=1)
        self.move_base = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        self._stop = False
        self._thread = threading.Thread(target=self._record_loop, name="recorder", daemon=True)
        self._thread.start()

    # --- callbacks ------------------------------------------------------------------
    def _on_event(self, msg):
        with self.lock:
            if self.recording:
                self.events.append(msg)

    def _on_reflection(self, msg):
        with self.lock:
            if self.recording:
                self.reflections.append(msg)

    def _on_status(self, msg):
        try:
            status = json.loads(msg.data)
        except ValueError:
            return
        with self.lock:
            if self.recording:
                self.statuses.append(status)

    def robot_pose(self):
        """(x, y, yaw) in the map frame, or None."""
        try:
            tr = self.tf_buffer.lookup_transform(self.map_frame, self.robot_frame, rospy.Time(0))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
            return None
        q = tr.transform.rotation
        yaw = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
        return tr.transform.translation.x, tr.transform.translation.y, yaw

    def _record_loop(self):
        period = 1.0 / self.record_rate
        while not self._stop and not rospy.is_shutdown():
            with self.lock:
                rec = self.recording
            if rec:
                p = self.robot_pose()
                if p is not None:
                    with self.lock:
                        if not self.path or math.hypot(p[0] - self.path[-1][1], p[1] - self.path[-1][2]) > 1e-4:
                            self.path.append((rospy.get_time(), p[0], p[1]))
            time.sleep(period)

    # --- stack access ---------------------------------------------------------------
    def wait_for_stack(self, timeout=60.0):
        """Waits for every service, the action server and the robot's tf; raises RuntimeError."""
        deadline = time.time() + timeout
        for name in (
            "/instruction/execute",
            "/goal_selector/select_goals",
            "/event_trigger/reset",
            "/event_trigger/enable",
            "/event_trigger/disable",
            "/e2map_server/get_emotion",
            "/e2map_navigation/make_plan",
        ):
            rospy.wait_for_service(name, max(1.0, deadline - time.time()))
        if not self.move_base.wait_for_server(rospy.Duration(max(1.0, deadline - time.time()))):
            raise RuntimeError("move_base action server not available")
        while self.robot_pose() is None:
            if time.time() > deadline:
                raise RuntimeError("no tf %s -> %s" % (self.map_frame, self.robot_frame))
            time.sleep(0.1)
        # the navigation is ready once it can plan on the served map
        from nav_msgs.srv import GetPlan

        make_plan = rospy.ServiceProxy("/e2map_navigation/make_plan", GetPlan)
        sx, sy, _ = self.scenario.start
        a = self.scenario.actors[0]
        while True:
            try:
                if make_plan(self._pose(sx, sy), self._pose(a.x + 1.0, a.y - 0.8), 0.0).plan.poses:
                    return
            except rospy.ServiceException:
                pass
            if time.time() > deadline:
                raise RuntimeError("the navigation plans no path on the map")
            time.sleep(0.2)

    def _pose(self, x, y, yaw=0.0):
        p = PoseStamped()
        p.header.frame_id = self.map_frame
        p.header.stamp = rospy.Time.now()
        p.pose.position.x = x
        p.pose.position.y = y
        p.pose.orientation.z = math.sin(0.5 * yaw)
        p.pose.orientation.w = math.cos(0.5 * yaw)
        return p

    def _trigger(self, which):
        return rospy.ServiceProxy("/event_trigger/" + which, Trigger)()

    def emotion_at(self, x, y):
        """(E(x), cost 0..100) of the map cell holding (x, y), from e2map_server."""
        p = PointStamped()
        p.header.frame_id = self.map_frame
        p.point.x, p.point.y = x, y
        res = rospy.ServiceProxy("/e2map_server/get_emotion", GetEmotion)(p)
        if not res.success:
            raise RuntimeError("get_emotion(%.2f, %.2f): %s" % (x, y, res.message))
        return float(res.emotion), int(res.cost)

    def cost_map(self, timeout=10.0):
        """The current full cost map (a new subscriber gets it from e2map_server)."""
        return rospy.wait_for_message("/e2map_server/cost_map", OccupancyGrid, timeout)

    def plan_goals(self):
        req = SelectGoalsRequest()
        req.instruction = self.scenario.instruction
        sx, sy, syaw = self.scenario.start
        req.start = self._pose(sx, sy, syaw)
        return rospy.ServiceProxy("/goal_selector/select_goals", SelectGoals)(req)

    # --- episodes -------------------------------------------------------------------
    def run_episode(self, index):
        """Runs one episode; returns its record (a dict, JSON-serialisable)."""
        self._trigger("reset")
        self._trigger("enable")
        with self.lock:
            self.path, self.events, self.reflections, self.statuses = [], [], [], []
            self.recording = True
        t0 = rospy.get_time()
        wall0 = time.time()
        req = SelectGoalsRequest()
        req.instruction = self.scenario.instruction
        resp = rospy.ServiceProxy("/instruction/execute", SelectGoals)(req)
        final = None
        if resp.success:
            deadline = t0 + self.scenario.episode_timeout
            while not rospy.is_shutdown() and rospy.get_time() < deadline:
                with self.lock:
                    done = [s for s in self.statuses if s.get("state") in FINAL_STATES]
                if done:
                    final = done[-1]
                    break
                time.sleep(0.05)
            if final is None:
                rospy.ServiceProxy("/instruction/cancel", Trigger)()
                final = {
                    "state": "timeout",
                    "goal": max([s.get("goal", 0) for s in self.statuses] or [0]),
                    "total": len(resp.goals),
                    "message": "no final state within %.0f s" % self.scenario.episode_timeout,
                }
        else:
            final = {"state": "failed", "goal": 0, "total": 0, "message": resp.message}
        # let a reflection of a late event arrive before closing the record
        wait_until = time.time() + 8.0
        while time.time() < wait_until:
            with self.lock:
                if len(self.reflections) >= len(self.events):
                    break
            time.sleep(0.05)
        with self.lock:
            self.recording = False
            path, events, reflections = list(self.path), list(self.events), list(self.reflections)
        duration = rospy.get_time() - t0
        pts = [(x, y) for _, x, y in path]
        actors = {}
        for a in self.scenario.actors:
            d = min_distance(pts, (a.x, a.y))
            actors[a.name] = {"min_distance": d if math.isfinite(d) else None, "position": [a.x, a.y]}
        return {
            "episode": index,
            "instruction": self.scenario.instruction,
            "state": final.get("state"),
            "message": final.get("message", ""),
            "goals_reached": int(final.get("goal", 0)),
            "goals_total": int(final.get("total", len(resp.goals))),
            "goals": [
                {"api": g.api, "objects": list(g.objects), "pose": [g.pose.pose.position.x, g.pose.pose.position.y]}
                for g in resp.goals
            ],
            "events": [event_dict(e, t0) for e in events],
            "reflections": [reflection_dict(r, t0) for r in reflections],
            "actors": actors,
            "path_length": path_length(pts),
            "duration": duration,
            "wall_time": time.time() - wall0,
            "path": [[round(t - t0, 3), round(x, 4), round(y, 4)] for t, x, y in path],
        }

    def return_to_start(self, timeout=40.0, yaw_tolerance=0.05):
        """Drives back to the scenario's start (trigger disabled); True when there."""
        self._trigger("disable")
        sx, sy, syaw = self.scenario.start
        goal = MoveBaseGoal()
        goal.target_pose = self._pose(sx, sy, syaw)
        self.move_base.send_goal(goal)
        ok = self.move_base.wait_for_result(rospy.Duration(timeout))
        if not ok:
            self.move_base.cancel_goal()
            return False
        if self.move_base.get_state() != GoalStatus.SUCCEEDED:
            return False
        # the navigation stops within its goal tolerance (0.3 m): close the rest in open floor
        # with a simple unicycle law, then turn in place to the start heading
        ok = self._drive_to(sx, sy, 0.03, 15.0) and self._turn_to(syaw, yaw_tolerance, 10.0)
        self.cmd_pub.publish(Twist())
        time.sleep(0.3)
        return ok

    def _servo(self, step, timeout):
        """Closed loop on /cmd_vel at 20 Hz: step(pose, cmd) fills the Twist cmd from the robot
        pose and returns True once there. True (robot stopped) when there; False when the pose
        is lost or timeout [s] passes first."""
        deadline = time.time() + timeout
        cmd = Twist()
        while time.time() < deadline and not rospy.is_shutdown():
            p = self.robot_pose()
            if p is None:
                return False
            if step(p, cmd):
                self.cmd_pub.publish(Twist())
                return True
            self.cmd_pub.publish(cmd)
            time.sleep(0.05)
        return False

    def _drive_to(self, x, y, tolerance, timeout):
        def step(p, cmd):
            dx, dy = x - p[0], y - p[1]
            dist = math.hypot(dx, dy)
            if dist < tolerance:
                return True
            err = math.atan2(dy, dx) - p[2]
            err = math.atan2(math.sin(err), math.cos(err))
            cmd.angular.z = max(-1.5, min(1.5, 2.5 * err))
            cmd.linear.x = min(0.3, 1.2 * dist) if abs(err) < 0.3 else 0.0
            return False

        return self._servo(step, timeout)

    def _turn_to(self, yaw, tolerance, timeout):
        def step(p, cmd):
            err = math.atan2(math.sin(yaw - p[2]), math.cos(yaw - p[2]))
            if abs(err) < tolerance:
                return True
            cmd.angular.z = max(-1.5, min(1.5, 2.0 * err))
            if abs(cmd.angular.z) < 0.2:
                cmd.angular.z = math.copysign(0.2, err)
            return False

        return self._servo(step, timeout)

    def close(self):
        self._stop = True
