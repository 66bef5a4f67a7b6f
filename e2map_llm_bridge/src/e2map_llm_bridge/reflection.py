"""Self-reflection pipeline without ROS: event (+ frames) -> description -> emotion ->
update request for ``e2map_server/update_emotion``, and a JSONL journal.

The update request is a plain dict mirroring e2map_msgs/UpdateEmotion's request::

    {"robot_pose": {"frame_id": "map", "x": .., "y": .., "yaw": ..},
     "score": s_emo, "object": "<label or ''>"}
"""

import json
import math
import os
import threading
from dataclasses import dataclass, field
from typing import List

from .descriptor import Description, EventDescriptor
from .errors import BridgeError
from .evaluator import Emotion, EmotionEvaluator
from .events import normalise_event


@dataclass
class ReflectionResult:
    """Outcome of one reflection."""

    event: dict
    description: Description
    emotion: Emotion
    update_request: dict
    image_files: List[str] = field(default_factory=list)

    def to_record(self):
        """The journal / e2map_msgs/Reflection fields as a dict."""
        return {"stamp": self.event.get("stamp"), "event": self.event,
                "description": self.description.text, "descriptor_model": self.description.model,
                "upsetness": self.emotion.upsetness, "guiltiness": self.emotion.guiltiness,
                "score": self.emotion.score, "upsetness_reason": self.emotion.upsetness_reason,
                "guiltiness_reason": self.emotion.guiltiness_reason, "evaluator_model": self.emotion.model,
                "update_request": self.update_request, "image_files": list(self.image_files)}


def build_update_request(event, emotion, score_range=(2.0, 6.0), use_object=False):
    """The update_emotion request of an event and its emotion (BridgeError if the event
    has no usable robot pose or the score is outside ``score_range``)."""
    ev = normalise_event(event)
    pose = ev.get("robot_pose") or {}
    if pose.get("x") is None or pose.get("y") is None:
        raise BridgeError("the event has no robot pose: cannot update the map", code="bad_request")
    score = float(emotion.score)
    if not (score_range[0] <= score <= score_range[1]):
        raise BridgeError("score %.1f outside the accepted range [%.1f, %.1f]" % (score, score_range[0], score_range[1]),
                          code="bad_score")
    return {"robot_pose": {"frame_id": ev.get("frame_id") or "map", "x": pose["x"], "y": pose["y"],
                           "yaw": pose.get("yaw") if pose.get("yaw") is not None else 0.0},
            "score": score, "object": ev.get("object", "") if use_object else ""}


class ReflectionPipeline(object):
    """``ReflectionPipeline(descriptor, evaluator).reflect(images, event) -> ReflectionResult``."""

    def __init__(self, descriptor=None, evaluator=None, config=None, score_range=(2.0, 6.0), use_object=False):
        self.descriptor = descriptor if descriptor is not None else EventDescriptor(config)
        self.evaluator = evaluator if evaluator is not None else EmotionEvaluator(config)
        self.score_range = score_range
        self.use_object = use_object

    def reflect(self, images, event, image_files=None):
        ev = normalise_event(event)
        description = self.descriptor.describe(images, ev)
        emotion = self.evaluator.evaluate(description.text, ev)
        req = build_update_request(ev, emotion, self.score_range, self.use_object)
        return ReflectionResult(event=ev, description=description, emotion=emotion, update_request=req,
                                image_files=list(image_files or []))


def _json_default(o):
    if hasattr(o, "tolist"):
        return o.tolist()
    return str(o)


def _clean(o):
    if isinstance(o, float) and not math.isfinite(o):
        return None
    if isinstance(o, dict):
        return {k: _clean(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_clean(v) for v in o]
    return o


class JournalWriter(object):
    """Appends one JSON object per line to a file (flushed and fsynced per record, so a
    crash loses at most the record being written). Thread safe."""

    def __init__(self, path):
        self.path = path
        d = os.path.dirname(os.path.abspath(path))
        os.makedirs(d, exist_ok=True)
        self._lock = threading.Lock()

    def append(self, record):
        line = json.dumps(_clean(record), sort_keys=True, default=_json_default, allow_nan=False)
        with self._lock:
            with open(self.path, "a") as f:
                f.write(line + "\n")
                f.flush()
                os.fsync(f.fileno())
        return line


def read_journal(path):
    """All records of a journal (lines that are not valid JSON are skipped)."""
    out = []
    if not os.path.isfile(path):
        return out
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            try:
                out.append(json.loads(line))
            except ValueError:
                continue
    return out


def save_frames(directory, stem, images, fmt="jpeg"):
    """Write the event frames as ``<stem>_<k>.jpg`` (atomic); returns the file names
    ("" for a frame that is None)."""
    from .e2map_io import atomic_write_bytes
    from .images import encode_image
    os.makedirs(directory, exist_ok=True)
    names = []
    for k, im in enumerate(images or []):
        if im is None:
            names.append("")
            continue
        data, mime = encode_image(im, fmt=fmt, max_side=0)
        ext = ".jpg" if mime == "image/jpeg" else ".png"
        path = os.path.join(directory, "%s_%d%s" % (stem, k, ext))
        atomic_write_bytes(path, data)
        names.append(path)
    return names
