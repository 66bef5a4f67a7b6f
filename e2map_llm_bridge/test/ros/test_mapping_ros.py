"""ROS adapters of the map builder: image and camera_info decoding, tf, pairing by stamp,
and a clear FrameError (naming the topic or frame) for every bad message."""

import math

import numpy as np
import pytest
import rospy
from e2map_llm_bridge_ros.mapping import FrameAssembler, depth_array, image_array, transform_matrix
from e2map_msgs.msg import SegmentationLabels
from geometry_msgs.msg import TransformStamped
from sensor_msgs.msg import CameraInfo, Image

from e2map_llm_bridge.map_builder import FrameError

TOPICS = {
    "depth": "/camera/depth/image_raw",
    "info": "/camera/depth/camera_info",
    "segmentation": "/camera/segmentation/image_raw",
    "labels": "/camera/segmentation/labels",
    "rgb": "/camera/rgb/image_raw",
}


def _image(arr, encoding, stamp=1.0, frame_id="camera_optical_frame", bigendian=False):
    msg = Image()
    msg.header.stamp = rospy.Time.from_sec(stamp)
    msg.header.frame_id = frame_id
    msg.height, msg.width = arr.shape[:2]
    msg.encoding = encoding
    msg.is_bigendian = int(bigendian)
    data = arr.astype(arr.dtype.newbyteorder(">" if bigendian else "<")).tobytes()
    msg.step = len(data) // msg.height
    msg.data = data
    return msg


def _info(w=6, h=4, fx=5.0):
    info = CameraInfo()
    info.width, info.height = w, h
    info.K = [fx, 0, 3.0, 0, fx, 2.0, 0, 0, 1]
    return info


def _tf(x=1.0):
    t = TransformStamped()
    t.header.frame_id, t.child_frame_id = "map", "camera_optical_frame"
    t.transform.translation.x = x
    t.transform.rotation.w = 1.0
    return t


def test_depth_decoding_float_and_millimetres_and_big_endian():
    d = np.array([[1.5, np.nan], [0.25, 3.0]], np.float32)
    np.testing.assert_array_equal(depth_array(_image(d, "32FC1"), "d"), d)
    np.testing.assert_array_equal(depth_array(_image(d, "32FC1", bigendian=True), "d"), d)
    mm = np.array([[1500, 0], [250, 3000]], np.uint16)
    out = depth_array(_image(mm, "16UC1"), "d")
    assert out.dtype == np.float32 and math.isnan(out[0, 1]) and out[1, 0] == pytest.approx(0.25)


def test_wrong_encoding_or_truncated_image_names_the_topic():
    with pytest.raises(FrameError, match=r"/cam/depth: encoding 'rgb8', expected 16UC1 or 32FC1 or mono16"):
        depth_array(_image(np.zeros((2, 2, 3), np.uint8), "rgb8"), "/cam/depth")
    msg = _image(np.zeros((2, 2), np.float32), "32FC1")
    msg.data = msg.data[:-4]
    with pytest.raises(FrameError, match="/cam/depth: 12 bytes of data"):
        image_array(msg, "/cam/depth", {"32FC1"})


def test_transform_matrix_of_a_yaw():
    t = _tf()
    t.transform.rotation.z, t.transform.rotation.w = math.sin(0.25), math.cos(0.25)
    m = transform_matrix(t)
    np.testing.assert_allclose(m[:2, :2], [[math.cos(0.5), -math.sin(0.5)], [math.sin(0.5), math.cos(0.5)]], atol=1e-12)
    t.transform.rotation.w = t.transform.rotation.z = 0.0
    with pytest.raises(FrameError, match="bad rotation"):
        transform_matrix(t)


def _assembler(lookup=None):
    return FrameAssembler(lookup or (lambda target, source, stamp: _tf()), TOPICS)


def _labels():
    msg = SegmentationLabels()
    msg.ids, msg.labels, msg.names = [1], ["chair"], ["chair_1"]
    return msg


def test_pairs_depth_and_segmentation_by_stamp():
    asm = _assembler()
    asm.on_info(_info())
    asm.on_labels(_labels())
    depth = np.ones((4, 6), np.float32)
    seg = np.ones((4, 6), np.uint16)
    assert asm.on_depth(_image(depth, "32FC1", stamp=1.0)) is None
    assert asm.on_segmentation(_image(seg, "16UC1", stamp=2.0)) is None  # another tick
    frame = asm.on_segmentation(_image(seg, "16UC1", stamp=1.0))
    assert frame is not None and frame.stamp == pytest.approx(1.0)
    assert frame.K == (5.0, 5.0, 3.0, 2.0) and frame.segmentation_labels == {1: "chair"}
    assert frame.pose[0, 3] == 1.0


def test_bad_camera_info_missing_labels_and_missing_tf_are_named():
    depth = _image(np.ones((4, 6), np.float32), "32FC1")
    seg = _image(np.ones((4, 6), np.uint16), "16UC1")
    asm = _assembler()
    asm.on_depth(depth)
    with pytest.raises(FrameError, match="no camera_info on /camera/depth/camera_info"):
        asm.on_segmentation(seg)
    asm.on_info(_info(w=8))
    asm.on_depth(depth)
    with pytest.raises(FrameError, match="camera_info is 8x4 but the depth image is 6x4"):
        asm.on_segmentation(seg)
    asm.on_info(_info(fx=float("nan")))
    asm.on_depth(depth)
    with pytest.raises(FrameError, match="not a pinhole camera"):
        asm.on_segmentation(seg)
    asm.on_info(_info())
    asm.on_depth(depth)
    with pytest.raises(FrameError, match="no id -> label table"):
        asm.on_segmentation(seg)

    def no_tf(target, source, stamp):
        raise RuntimeError("frame camera_optical_frame does not exist")

    asm = _assembler(no_tf)
    asm.on_info(_info())
    asm.on_labels(_labels())
    asm.on_depth(depth)
    with pytest.raises(FrameError, match=r"no transform map <- camera_optical_frame at t=1.000"):
        asm.on_segmentation(seg)
