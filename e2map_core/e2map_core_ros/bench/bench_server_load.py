#!/usr/bin/env python3
"""e2map_server under load: update_emotion at 100 calls/s for 60 s with cost-map subscribers.

Usage: python3 bench_server_load.py OUT.json   (E2MAP_BENCH_LOAD_S sets the duration, default 60)
On a private master (a roscore on a free port), starts e2map_server on a copy of the sample
room with ~autosave on (every update journaled and fsynced before the reply) and three
subscribers (rostopic hz) of ~cost_map and ~cost_map_updates, then calls update_emotion at
100 calls/s (robot positions drawn with a fixed seed) and samples the server's resident
memory once a second. Writes:
  server_update_p50_ms/_p99_ms  round trip of the call as the client sees it
  server_update_calls           calls made; server_update_failed: calls that raised, were
                                refused or were not persisted
  server_update_rate_hz         calls per second achieved
  server_rss_start_mb/_end_mb   server RSS after the first tenth of the run and at its end
  server_rss_growth_mb          their difference (flat memory: about 0)
"""

import json
import math
import os
import random
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOM = os.path.abspath(os.path.join(HERE, "..", "..", "..", "config", "maps", "room"))
FILES = ["e2map.yaml", "occupancy.yaml", "occupancy.pgm", "features.npy", "feature_cells.npy"]
FILES += ["emotion.npy", "emotion_cells.npy", "labels.npy"]
RATE = 100.0


def free_port():
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


def percentile(values, q):
    """Nearest-rank percentile (q in [0, 100]) of a non-empty list."""
    v = sorted(values)
    return v[max(0, min(len(v) - 1, int(math.ceil(q / 100.0 * len(v))) - 1))]


def rss_mb(pid):
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def stop(procs):
    for p in procs:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGINT)
    for p in procs:
        try:
            p.wait(10.0)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()


def drive(duration, server_pid):
    """The client loop: (latencies [ms], failed calls, samples of the server RSS [MB], seconds)."""
    import rospy
    from e2map_msgs.srv import UpdateEmotion
    from geometry_msgs.msg import PoseStamped

    rospy.init_node("bench_server_load", anonymous=True)
    rospy.wait_for_service("/e2map_server/update_emotion", timeout=60.0)
    update = rospy.ServiceProxy("/e2map_server/update_emotion", UpdateEmotion, persistent=True)
    rng = random.Random(7)
    latencies, failed, rss = [], 0, []
    start = time.monotonic()
    next_rss = start
    k = 0
    while time.monotonic() - start < duration:
        due = start + k / RATE
        time.sleep(max(0.0, due - time.monotonic()))
        pose = PoseStamped()
        pose.header.frame_id = "map"
        pose.pose.position.x, pose.pose.position.y = rng.uniform(0.4, 7.6), rng.uniform(0.4, 7.6)
        pose.pose.orientation.w = 1.0
        t0 = time.monotonic()
        try:
            r = update(robot_pose=pose, score=rng.choice([3.0, 4.0, 5.0, 6.0]), object="")
            ok = r.success and r.persisted
        except rospy.ServiceException:
            ok = False
            update = rospy.ServiceProxy("/e2map_server/update_emotion", UpdateEmotion, persistent=True)
        latencies.append((time.monotonic() - t0) * 1000.0)
        failed += 0 if ok else 1
        k += 1
        if time.monotonic() >= next_rss:
            rss.append((time.monotonic() - start, rss_mb(server_pid)))
            next_rss += 1.0
    return latencies, failed, rss, time.monotonic() - start


def main(out_path):
    duration = float(os.environ.get("E2MAP_BENCH_LOAD_S", "60"))
    tmp = tempfile.mkdtemp(prefix="e2map_bench_load_")
    os.environ["ROS_MASTER_URI"] = "http://localhost:%d" % free_port()
    os.environ["ROS_HOME"] = tmp
    os.environ["ROS_LOG_DIR"] = os.path.join(tmp, "log")
    live = os.path.join(tmp, "room")
    os.makedirs(live)
    for f in FILES:
        shutil.copy(os.path.join(ROOM, f), live)
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL, "start_new_session": True}
    procs = [subprocess.Popen(["roscore", "-p", os.environ["ROS_MASTER_URI"].rsplit(":", 1)[1]], **quiet)]
    try:
        time.sleep(2.0)
        server = subprocess.Popen(
            ["rosrun", "e2map_core_ros", "e2map_server", "__name:=e2map_server", "_map:=" + live, "_autosave:=true"],
            **quiet,
        )
        procs.append(server)
        for topic in ("cost_map", "cost_map_updates", "cost_map_updates"):
            procs.append(subprocess.Popen(["rostopic", "hz", "/e2map_server/" + topic], **quiet))
        latencies, failed, rss, seconds = drive(duration, server.pid)
    finally:
        stop(procs[1:])
        stop(procs[:1])
        shutil.rmtree(tmp, ignore_errors=True)
    settled = [m for t, m in rss if t >= duration / 10.0] or [m for _t, m in rss]
    out = {
        "server_update_p50_ms": round(percentile(latencies, 50), 3),
        "server_update_p99_ms": round(percentile(latencies, 99), 3),
        "server_update_calls": len(latencies),
        "server_update_failed": failed,
        "server_update_rate_hz": round(len(latencies) / seconds, 1),
        "server_rss_start_mb": round(settled[0], 1),
        "server_rss_end_mb": round(settled[-1], 1),
        "server_rss_growth_mb": round(settled[-1] - settled[0], 1),
    }
    with open(out_path, "w") as f:
        json.dump(out, f, indent=2, sort_keys=True)
    print(json.dumps(out, sort_keys=True))
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "server_load.json"))
