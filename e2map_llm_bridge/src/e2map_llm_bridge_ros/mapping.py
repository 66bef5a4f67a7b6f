"""ROS adapters of the map builder: sensor messages + tf -> map_builder.Frame, and a bag reader.

Used by the live node (nodes/map_builder) and the offline tool (``python3 -m
e2map_llm_bridge_ros.map_bag``). Images of one camera tick are paired by their exact
header stamp (the depth image, optionally the segmentation and RGB images, and the
camera_info of the depth camera); the camera pose is the tf transform map <- the depth
image's frame at that stamp. Every problem is a FrameError naming the topic or the frame.
"""

import math

import numpy as np

from e2map_llm_bridge.map_builder import Frame, FrameError

_DTYPES = {
    "32FC1": (np.float32, 1),
    "16UC1": (np.uint16, 1),
    "mono16": (np.uint16, 1),
    "rgb8": (np.uint8, 3),
    "bgr8": (np.uint8, 3),
}


def image_array(msg, topic, want):
    """sensor_msgs/Image -> numpy array; ``want`` is the set of accepted encodings."""
    if msg.encoding not in want:
        raise FrameError("%s: encoding %r, expected %s" % (topic, msg.encoding, " or ".join(sorted(want))))
    dtype, ch = _DTYPES[msg.encoding]
    itemsize = np.dtype(dtype).itemsize
    if msg.width <= 0 or msg.height <= 0 or msg.step < msg.width * ch * itemsize:
        raise FrameError("%s: bad image geometry %dx%d step %d" % (topic, msg.width, msg.height, msg.step))
    if len(msg.data) < msg.step * msg.height:
        raise FrameError("%s: %d bytes of data for %d rows of %d" % (topic, len(msg.data), msg.height, msg.step))
    dt = np.dtype(dtype).newbyteorder(">" if msg.is_bigendian else "<")
    rows = np.frombuffer(msg.data, dtype=np.uint8, count=msg.step * msg.height).reshape(msg.height, msg.step)
    arr = rows[:, : msg.width * ch * itemsize].copy().view(dt).reshape(msg.height, msg.width, ch)
    arr = arr.astype(dtype, copy=False)
    if msg.encoding == "bgr8":
        arr = arr[:, :, ::-1]
    return np.ascontiguousarray(arr[:, :, 0] if ch == 1 else arr)


def depth_array(msg, topic):
    """A depth image in metres: 32FC1 as is, 16UC1 / mono16 as millimetres (0 = no return)."""
    arr = image_array(msg, topic, {"32FC1", "16UC1", "mono16"})
    if arr.dtype == np.uint16:
        arr = np.where(arr == 0, np.nan, arr.astype(np.float32) / 1000.0).astype(np.float32)
    return arr


def intrinsics(info, topic, width, height):
    """(fx, fy, cx, cy) from sensor_msgs/CameraInfo, checked against the image size."""
    if info is None:
        raise FrameError("no camera_info on %s for this frame" % topic)
    if (info.width, info.height) != (width, height):
        raise FrameError("%s is %dx%d but the depth image is %dx%d" % (topic, info.width, info.height, width, height))
    k = list(info.K)
    fx, fy, cx, cy = k[0], k[4], k[2], k[5]
    if not all(math.isfinite(v) for v in k) or fx <= 0 or fy <= 0 or not (0 <= cx < width and 0 <= cy < height):
        raise FrameError("%s: K %s is not a pinhole camera of this image" % (topic, k))
    return (fx, fy, cx, cy)


def transform_matrix(tf_msg):
    """geometry_msgs/TransformStamped -> 4x4 float64."""
    t, q = tf_msg.transform.translation, tf_msg.transform.rotation
    x, y, z, w = q.x, q.y, q.z, q.w
    n = math.sqrt(x * x + y * y + z * z + w * w)
    if not math.isfinite(n) or n < 1e-9:
        raise FrameError("transform %s -> %s has a bad rotation" % (tf_msg.header.frame_id, tf_msg.child_frame_id))
    x, y, z, w = x / n, y / n, z / n, w / n
    m = np.eye(4)
    m[:3, :3] = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]
    m[:3, 3] = [t.x, t.y, t.z]
    return m


def labels_table(msg):
    """e2map_msgs/SegmentationLabels -> {id: label}."""
    if len(msg.ids) != len(msg.labels):
        raise FrameError("segmentation labels: %d ids but %d labels" % (len(msg.ids), len(msg.labels)))
    return {int(i): str(lbl) for i, lbl in zip(msg.ids, msg.labels)}


class FrameAssembler(object):
    """Pairs the messages of one camera tick by stamp and builds a Frame.

    ``lookup(target, source, stamp) -> TransformStamped`` is a tf2 lookup (live: a
    tf2_ros.Buffer; bags: tf2_py.BufferCore filled from /tf and /tf_static). Call the
    ``on_*`` methods with messages; each returns the finished Frame(s) (or raises
    FrameError for a frame that must be skipped)."""

    def __init__(self, lookup, topics, map_frame="map", need_segmentation=True, need_rgb=False, keep=30):
        self.lookup = lookup
        self.topics = topics  # dict: depth, info, segmentation, labels, rgb
        self.map_frame = map_frame
        self.need_segmentation = need_segmentation
        self.need_rgb = need_rgb
        self.keep = keep
        self._parts = {}  # stamp (ns) -> dict
        self.info = None
        self.labels = {}

    def on_info(self, msg):
        self.info = msg

    def on_labels(self, msg):
        self.labels = labels_table(msg)

    def _add(self, kind, msg):
        key = msg.header.stamp.to_nsec() if hasattr(msg.header.stamp, "to_nsec") else int(msg.header.stamp)
        part = self._parts.setdefault(key, {})
        part[kind] = msg
        if len(self._parts) > self.keep:  # an image whose partner never came
            del self._parts[min(self._parts)]
        if self._complete(part):
            del self._parts[key]
            return self.build(part)
        return None

    def on_depth(self, msg):
        return self._add("depth", msg)

    def on_segmentation(self, msg):
        return self._add("segmentation", msg)

    def on_rgb(self, msg):
        return self._add("rgb", msg)

    def _complete(self, part):
        return (
            "depth" in part
            and ("segmentation" in part or not self.need_segmentation)
            and ("rgb" in part or not self.need_rgb)
        )

    def build(self, part):
        d = part["depth"]
        depth = depth_array(d, self.topics["depth"])
        h, w = depth.shape
        K = intrinsics(self.info, self.topics["info"], w, h)
        frame_id = d.header.frame_id
        if not frame_id:
            raise FrameError("%s: empty header.frame_id, cannot place the camera" % self.topics["depth"])
        try:
            tf = self.lookup(self.map_frame, frame_id, d.header.stamp)
        except Exception as exc:  # noqa: BLE001 - tf2 raises LookupException, ExtrapolationException, ...
            raise FrameError(
                "no transform %s <- %s at t=%.3f: %s" % (self.map_frame, frame_id, d.header.stamp.to_sec(), exc)
            )
        seg = None
        if "segmentation" in part:
            seg = image_array(part["segmentation"], self.topics["segmentation"], {"16UC1", "mono16"})
            if not self.labels:
                raise FrameError("no id -> label table on %s yet" % self.topics["labels"])
        rgb = image_array(part["rgb"], self.topics["rgb"], {"rgb8", "bgr8"}) if "rgb" in part else None
        return Frame(
            stamp=d.header.stamp.to_sec(),
            depth=depth,
            K=K,
            pose=transform_matrix(tf),
            rgb=rgb,
            segmentation=seg,
            segmentation_labels=dict(self.labels),
        )
