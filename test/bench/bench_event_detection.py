#!/usr/bin/env python3
"""make bench part: the event detector (e2map_event_detector) against the simulator's
ground-truth triggers, over the episodes of an evaluation run with both (make eval runs the
detector beside the triggers): event_detection_precision, event_detection_recall,
event_detection_episodes and event_detection_static_events (detections in the static room,
aim 0). Reads results/eval.json when it has them (the figures then come from that `make eval`
run); otherwise runs a short evaluation (E2Map, the first three instructions of every
scenario, EVAL_NAME=bench_eval) and reads results/bench_eval.json.

    python3 test/bench/bench_event_detection.py <out.json>
"""

import json
import os
import subprocess
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


def _figures(path):
    if not os.path.exists(path):
        return None
    with open(path, encoding="utf-8") as f:
        det = json.load(f).get("event_detection") or {}
    if not det.get("episodes"):
        return None
    return {
        "event_detection_precision": det["precision"] if det["precision"] is not None else 0.0,
        "event_detection_recall": det["recall"] if det["recall"] is not None else 0.0,
        "event_detection_episodes": det["episodes"],
        "event_detection_static_events": det.get("static_detections", 0),
    }


def main(out):
    figures = _figures(os.path.join(ROOT, "results", "eval.json"))
    if figures is None:
        env = dict(os.environ, METHOD="e2map", EPISODES="3", EVAL_NAME="bench_eval", NOVEL_AUTHORS="0", DETECTOR="1")
        subprocess.run(["bash", os.path.join(ROOT, "tools", "eval.sh")], env=env, check=False)
        figures = _figures(os.path.join(ROOT, "results", "bench_eval.json"))
    if figures is None:
        print("bench_event_detection: no evaluation with the detector to read", file=sys.stderr)
        return 1
    with open(out, "w", encoding="utf-8") as f:
        json.dump(figures, f, indent=2)
    print(json.dumps(figures))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "/tmp/bench_event_detection.json"))
