#!/usr/bin/env python3
"""Cuts the window around the first e2map_msgs/Event of an episode bag recorded by the
evaluation (`roslaunch launch/sim_demo.launch record:=true`, test/nodes/eval_runner.py) into a
small lz4 bag that the reflection loop can replay (test/bags/replay.launch):

    python3 test/bags/trim_event_bag.py <episode.bag> <out.bag> [--before 3.5] [--after 3.5]

Kept: /tf, /odom, /scan, /camera/rgb/image_raw and the event, from --before s before the event
to --after s after it, and /tf_static (latched, recorded once at the episode start) moved to
the window's start so the replay does not wait for it. The output is written to <out>.part
and renamed when complete.
"""

import argparse
import os
import sys

import rosbag
import rospy

TOPICS = ("/tf", "/odom", "/scan", "/camera/rgb/image_raw", "/e2map/event")
EVENT = "/e2map/event"


def trim(src, dst, before, after):
    """Writes the window around the first event of src to dst; returns (event time, messages)."""
    with rosbag.Bag(src) as bag:
        t_evt = next((t.to_sec() for _, _, t in bag.read_messages(topics=[EVENT])), None)
        if t_evt is None:
            raise SystemExit("%s: no %s message: nothing to cut around" % (src, EVENT))
        start = rospy.Time.from_sec(max(0.0, t_evt - before))
        end = rospy.Time.from_sec(t_evt + after)
        static = [m for _, m, _ in bag.read_messages(topics=["/tf_static"])]
        n = 0
        part = dst + ".part"
        with rosbag.Bag(part, "w", compression="lz4") as out:
            for m in static[-1:]:
                out.write("/tf_static", m, start)
                n += 1
            for topic, m, t in bag.read_messages(topics=list(TOPICS), start_time=start, end_time=end):
                out.write(topic, m, t)
                n += 1
    os.replace(part, dst)
    return t_evt, n


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("src")
    ap.add_argument("dst")
    ap.add_argument("--before", type=float, default=3.5, help="s before the event (default 3.5)")
    ap.add_argument("--after", type=float, default=3.5, help="s after the event (default 3.5)")
    a = ap.parse_args(argv)
    if not os.path.isfile(a.src):
        print("trim_event_bag: %s: no such bag" % a.src, file=sys.stderr)
        return 2
    t_evt, n = trim(a.src, a.dst, a.before, a.after)
    print("trim_event_bag: event at %.2f s; %d messages -> %s" % (t_evt, n, a.dst))
    return 0


if __name__ == "__main__":
    sys.exit(main())
