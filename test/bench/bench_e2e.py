#!/usr/bin/env python3
"""End-to-end latencies through ROS, on a private master (a roscore on a free port).

Usage: python3 test/bench/bench_e2e.py OUT.json [EVENTS]
Starts launch/navigation.launch (sample room config/maps/room/room.yaml, kinematic base at
(1.5, 2.6) below the chair, real config) and repeats EVENTS times (default 50): goal
(5.0, 2.6) sent, its first global plan received, then update_emotion (score 6) beside the
chair, as test/navigation_emotion.test does; the goal is then cancelled, the emotion reset
and the robot sent back to the start. Writes:
  event_to_replan_ms_p50/_p99  update_emotion call -> the next /e2map_navigation/global_plan
                               (planner_frequency is 0: a plan comes only from that change)
  event_to_replan_events       events that got a replan within 3 s (the others are counted
                               in event_to_replan_missed)
  event_replan_reflected       of those, plans that keep more clearance from the chair
  server_update_ms_p50/_p99    round trip of the update_emotion call as a client sees it
Then launch/llm_bridge.launch (offline backends, the sample room's E2Map, no reflection
node), one warm-up instruction (the encoder and map are loaded), and 10 instructions
"go to the fridge" published on /e2map/instruction:
  instruction_to_first_goal_ms_p50/_max  publish -> the first /move_base/goal it causes
"""

import json
import math
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
CHAIR = (2.95, 2.95, 3.45, 3.45)  # config/maps/room/objects.yaml: min x, min y, max x, max y [m]
START, GOAL, EVENT = (1.5, 2.6), (5.0, 2.6), (3.5, 2.65)


def free_port():
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


def percentile(values, q):
    """Nearest-rank percentile (q in [0, 100]) of a non-empty list."""
    v = sorted(values)
    return v[max(0, min(len(v) - 1, int(math.ceil(q / 100.0 * len(v))) - 1))]


def clearance(path):
    """Smallest distance [m] from the path's poses to the chair's box."""
    best = float("inf")
    for q in path.poses:
        x, y = q.pose.position.x, q.pose.position.y
        best = min(best, math.hypot(max(CHAIR[0] - x, 0.0, x - CHAIR[2]), max(CHAIR[1] - y, 0.0, y - CHAIR[3])))
    return best


def start_ros(tmp):
    """(roscore, roslaunch) processes on a private master; the environment is set for rospy."""
    os.environ["ROS_MASTER_URI"] = "http://localhost:%d" % free_port()
    os.environ["ROS_HOME"] = tmp
    os.environ["ROS_LOG_DIR"] = os.path.join(tmp, "log")
    port = os.environ["ROS_MASTER_URI"].rsplit(":", 1)[1]
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL, "start_new_session": True}
    core = subprocess.Popen(["roscore", "-p", port], **quiet)
    launch = os.path.join(ROOT, "launch", "navigation.launch")
    args = ["x:=%.2f" % START[0], "y:=%.2f" % START[1], "output:=log"]
    nav = subprocess.Popen(["roslaunch", "--wait", launch] + args, **quiet)
    bridge_launch = os.path.join(ROOT, "launch", "llm_bridge.launch")
    bridge_args = ["map:=%s" % os.path.join(ROOT, "config", "maps", "room"), "backend:=offline"]
    bridge_args += ["reflection:=false", "output:=log"]
    bridge = subprocess.Popen(["roslaunch", "--wait", bridge_launch] + bridge_args, **quiet)
    return core, nav, bridge


def stop(procs):
    """SIGINT, then SIGKILL after 10 s, to each process group started here."""
    for p in procs:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGINT)
    for p in procs:
        try:
            p.wait(10.0)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()


class Bench:
    """The ROS side: plan subscriber, move_base client, e2map_server services."""

    def __init__(self):
        import actionlib
        import rospy
        from e2map_msgs.srv import ResetEmotion, UpdateEmotion
        from move_base_msgs.msg import MoveBaseAction
        from nav_msgs.msg import Path

        self.rospy = rospy
        rospy.init_node("bench_e2e", disable_signals=True)
        self.lock = threading.Lock()
        self.plans = []  # (perf_counter at receipt, Path)
        rospy.Subscriber("/e2map_navigation/global_plan", Path, self.on_plan, queue_size=10)
        self.client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        if not self.client.wait_for_server(rospy.Duration(60.0)):
            raise RuntimeError("no move_base action server within 60 s")
        rospy.wait_for_service("/e2map_server/update_emotion", 30.0)
        self.update = rospy.ServiceProxy("/e2map_server/update_emotion", UpdateEmotion, persistent=True)
        self.reset = rospy.ServiceProxy("/e2map_server/reset_emotion", ResetEmotion)

    def instruction_ms(self, text):
        """ms from publishing an instruction to the first move_base goal after it, or None."""
        from move_base_msgs.msg import MoveBaseActionGoal
        from std_msgs.msg import String
        from std_srvs.srv import Trigger

        if not hasattr(self, "instr_pub"):
            self.goals = []
            self.rospy.Subscriber("/move_base/goal", MoveBaseActionGoal, self.on_goal, queue_size=10)
            self.instr_pub = self.rospy.Publisher("/e2map/instruction", String, queue_size=1)
            self.rospy.wait_for_service("/instruction/cancel", 120.0)
            self.rospy.wait_for_service("/goal_selector/select_goals", 120.0)
            self.cancel = self.rospy.ServiceProxy("/instruction/cancel", Trigger)
            time.sleep(1.0)  # publisher connected
        t0 = time.perf_counter()
        self.instr_pub.publish(String(data=text))
        deadline, got = t0 + 30.0, None
        while got is None and time.perf_counter() < deadline:
            with self.lock:
                got = next((t for t in self.goals if t > t0), None)
            time.sleep(0.002)
        self.cancel()
        self.client.cancel_all_goals()
        self.go(START, 20.0)
        time.sleep(0.5)
        return None if got is None else (got - t0) * 1000.0

    def on_goal(self, msg):
        with self.lock:
            self.goals.append(time.perf_counter())

    def on_plan(self, msg):
        with self.lock:
            self.plans.append((time.perf_counter(), msg))

    def pose(self, xy):
        from geometry_msgs.msg import PoseStamped

        p = PoseStamped()
        p.header.frame_id = "map"
        p.header.stamp = self.rospy.Time.now()
        p.pose.position.x, p.pose.position.y = xy
        p.pose.orientation.w = 1.0
        return p

    def plan_after(self, t, timeout):
        """The first plan received after perf_counter time t, or None within timeout s."""
        deadline = time.perf_counter() + timeout
        while time.perf_counter() < deadline:
            with self.lock:
                later = [(tr, p) for tr, p in self.plans if tr > t]
            if later:
                return later[0]
            time.sleep(0.002)
        return None

    def go(self, xy, wait):
        """Sends a goal; waits for its result up to wait s (0: not at all)."""
        from move_base_msgs.msg import MoveBaseGoal

        goal = MoveBaseGoal()
        goal.target_pose = self.pose(xy)
        self.client.send_goal(goal)
        if wait:
            self.client.wait_for_result(self.rospy.Duration(wait))

    def event(self):
        """(ms to the replan or None, update round trip ms, the replan keeps more clearance)."""
        sent = time.perf_counter()
        self.go(GOAL, 0)
        first = self.plan_after(sent, 10.0)
        if first is None:
            raise RuntimeError("no global plan within 10 s of a goal")
        t0 = time.perf_counter()
        res = self.update(robot_pose=self.pose(EVENT), score=6.0, object="")
        t1 = time.perf_counter()
        if not res.success:
            raise RuntimeError("update_emotion refused: %s" % res.message)
        # From t0, not t1: the replan may reach us before the service's response does.
        after = self.plan_after(t0, 3.0)
        self.client.cancel_all_goals()
        self.client.wait_for_result(self.rospy.Duration(2.0))
        self.reset()
        self.go(START, 20.0)
        time.sleep(0.5)  # the reset's costmap update lands before the next goal
        if after is None:
            return None, (t1 - t0) * 1000.0, False
        return (after[0] - t0) * 1000.0, (t1 - t0) * 1000.0, clearance(after[1]) > clearance(first[1]) + 0.05


def measure(n):
    bench = Bench()
    replan, server, reflected = [], [], 0
    for _ in range(n):
        ms, rt, better = bench.event()
        server.append(rt)
        if ms is not None:
            replan.append(ms)
            reflected += 1 if better else 0
    if not replan:
        raise RuntimeError("no event was followed by a replan")
    bench.instruction_ms("go to the fridge")  # warm-up
    instr = [bench.instruction_ms("go to the fridge") for _ in range(10)]
    if None in instr:
        raise RuntimeError("an instruction gave no move_base goal within 30 s")
    return {
        "instruction_to_first_goal_ms_p50": round(percentile(instr, 50), 2),
        "instruction_to_first_goal_ms_max": round(max(instr), 2),
        "event_to_replan_ms_p50": round(percentile(replan, 50), 2),
        "event_to_replan_ms_p99": round(percentile(replan, 99), 2),
        "event_to_replan_events": len(replan),
        "event_to_replan_missed": n - len(replan),
        "event_replan_reflected": reflected,
        "server_update_ms_p50": round(percentile(server, 50), 2),
        "server_update_ms_p99": round(percentile(server, 99), 2),
    }


def main(out_path, n):
    tmp = tempfile.mkdtemp(prefix="e2map_bench_e2e.")
    procs = start_ros(tmp)
    try:
        result = measure(n)
    finally:
        stop(reversed(procs))
        shutil.rmtree(tmp, ignore_errors=True)
    with open(out_path, "w") as fh:
        json.dump(result, fh, indent=2, sort_keys=True)
    for k in sorted(result):
        print("  %-36s %s" % (k, result[k]))
    return 0


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        print("usage: bench_e2e.py OUT.json [EVENTS]", file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) == 3 else 50))
