"""Reflection journal: one JSON object per line, the three frames as PNG files beside it.

ROS-free (the reflection node hands it plain dicts and RGB numpy arrays). Each record
is appended with a single write + flush + fsync, so a crash leaves whole lines only;
each image is written to a temporary file and renamed. Image file names in a record are
relative to the journal's directory, so the journal can be moved with its images.
"""

import json
import os

import numpy as np

FRAME_TAGS = ("t-h", "t", "t+h")


class Journal:
    """Append-only JSONL journal at ``path``; images go to ``<dir>/<stem>_images/``."""

    def __init__(self, path, save_images=True):
        if not path:
            raise ValueError("journal path is empty")
        self.path = os.path.abspath(os.path.expanduser(path))
        self.directory = os.path.dirname(self.path)
        stem = os.path.splitext(os.path.basename(self.path))[0]
        self.image_dir_name = stem + "_images"
        self.image_dir = os.path.join(self.directory, self.image_dir_name)
        self.save_images = bool(save_images)
        os.makedirs(self.directory, exist_ok=True)
        if self.save_images:
            os.makedirs(self.image_dir, exist_ok=True)

    def save_frames(self, key, frames):
        """Write the frames (RGB uint8 [H, W, 3] arrays, in time order) as PNG files named
        ``<key>_<k>_<tag>.png``; returns the names relative to the journal directory
        ("" for a frame that is None). ``key`` is a file-name-safe event id."""
        if not self.save_images:
            return ["" for _ in frames]
        import cv2

        names = []
        for k, rgb in enumerate(frames):
            if rgb is None:
                names.append("")
                continue
            arr = np.asarray(rgb)
            if arr.dtype != np.uint8 or arr.ndim != 3 or arr.shape[2] != 3:
                raise ValueError("frame %d is not a uint8 [H, W, 3] array" % k)
            tag = FRAME_TAGS[k] if k < len(FRAME_TAGS) else str(k)
            name = "%s_%d_%s.png" % (key, k, tag.replace("+", "p").replace("-", "m"))
            final = os.path.join(self.image_dir, name)
            tmp = final + ".tmp.png"
            if not cv2.imwrite(tmp, np.ascontiguousarray(arr[:, :, ::-1])):
                raise IOError("could not write %s" % tmp)
            os.replace(tmp, final)
            names.append(os.path.join(self.image_dir_name, name))
        return names

    def absolute(self, name):
        """Absolute path of a name returned by save_frames ("" stays "")."""
        return os.path.join(self.directory, name) if name else ""

    def append(self, record):
        """Append one record (a JSON-serialisable dict) as a line."""
        line = json.dumps(record, sort_keys=True, allow_nan=False) + "\n"
        fd = os.open(self.path, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o644)
        try:
            os.write(fd, line.encode("utf-8"))
            os.fsync(fd)
        finally:
            os.close(fd)

    def read(self):
        """Every record of the journal, in order ([] if it does not exist yet)."""
        if not os.path.exists(self.path):
            return []
        with open(self.path, "r") as f:
            return [json.loads(ln) for ln in f if ln.strip()]


def event_file_key(stamp_ns, event_type):
    """File-name-safe id of an event, e.g. ``evt_12_500000000_collision``."""
    safe = "".join(c if c.isalnum() or c in "-_" else "_" for c in str(event_type)) or "event"
    return "evt_%d_%09d_%s" % (stamp_ns // 1000000000, stamp_ns % 1000000000, safe)
