"""The offline map tool on bags that are not what it needs: a clear message naming the topic or
the problem, a non-zero exit, and no map directory written."""

import numpy as np
import rosbag
import rospy
from e2map_llm_bridge_ros import map_bag
from e2map_msgs.msg import SegmentationLabels
from geometry_msgs.msg import TransformStamped
from sensor_msgs.msg import CameraInfo, Image
from tf2_msgs.msg import TFMessage


def _tf(stamp):
    t = TransformStamped()
    t.header.stamp = stamp
    t.header.frame_id, t.child_frame_id = "map", "camera_optical_frame"
    t.transform.rotation.w = 1.0
    return TFMessage(transforms=[t])


def _image(stamp, encoding, arr):
    msg = Image()
    msg.header.stamp, msg.header.frame_id = stamp, "camera_optical_frame"
    msg.height, msg.width = arr.shape[:2]
    msg.encoding, msg.step = encoding, arr.strides[0]
    msg.data = arr.tobytes()
    return msg


def _info(stamp, w, h):
    info = CameraInfo()
    info.header.stamp = stamp
    info.width, info.height = w, h
    info.K = [20.0, 0, w / 2.0, 0, 20.0, h / 2.0, 0, 0, 1]
    return info


def test_a_bag_without_the_camera_topics_is_refused_naming_them(tmp_path, capsys):
    path = str(tmp_path / "tf_only.bag")
    with rosbag.Bag(path, "w") as bag:
        bag.write("/tf", _tf(rospy.Time(1)), rospy.Time(1))
    code = map_bag.main(["--bag", path, "--out", str(tmp_path / "map"), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2
    assert "the bag has no /camera/depth/image_raw, /camera/depth/camera_info" in err and "/tf" in err
    assert not (tmp_path / "map").exists()


def _bad_depth_bag(path, with_segmentation):
    with rosbag.Bag(path, "w") as bag:
        for k in range(3):
            t = rospy.Time(1 + k)
            bag.write("/tf", _tf(t), t)
            bag.write("/camera/depth/camera_info", _info(t, 8, 6), t)
            bag.write("/camera/depth/image_raw", _image(t, "rgb8", np.zeros((6, 8, 3), np.uint8)), t)
            bag.write("/camera/segmentation/labels", SegmentationLabels(ids=[1], labels=["wall"], names=[""]), t)
            if with_segmentation:
                seg = _image(t, "16UC1", np.ones((6, 8), np.uint16))
                bag.write("/camera/segmentation/image_raw", seg, t)


def test_a_bag_whose_frames_are_all_unusable_writes_nothing(tmp_path, capsys):
    path = str(tmp_path / "no_seg.bag")
    _bad_depth_bag(path, with_segmentation=False)
    out = str(tmp_path / "map")
    code = map_bag.main(["--bag", path, "--out", out, "--quiet"])
    err = capsys.readouterr().err
    assert code == 2 and "the bag has no /camera/segmentation/image_raw" in err
    path = str(tmp_path / "bad_depth.bag")
    _bad_depth_bag(path, with_segmentation=True)
    code = map_bag.main(["--bag", path, "--out", out, "--quiet", "--labels-topic", "/tf"])
    assert code == 2 and "/tf is tf2_msgs/TFMessage in the bag, expected e2map_msgs/SegmentationLabels" in (
        capsys.readouterr().err
    )
    code = map_bag.main(["--bag", path, "--out", out, "--quiet"])
    err = capsys.readouterr().err
    assert code == 1, err
    assert "skipped 3 frame(s): /camera/depth/image_raw: encoding 'rgb8', expected 16UC1 or 32FC1 or mono16" in err
    assert "no usable frame" in err
    assert not (tmp_path / "map").exists()


def test_a_missing_bag_file_is_named(tmp_path, capsys):
    assert map_bag.main(["--bag", str(tmp_path / "none.bag"), "--out", str(tmp_path / "m"), "--quiet"]) == 2
    assert "bag not found" in capsys.readouterr().err
