"""LM-Nav's topological graph from a small mapping bag (cli topo-graph): keyframe spacing along
the robot's route, node poses from tf, node features from the map builder's pixel encoder."""

import json

import numpy as np
import rosbag
import rospy
from e2map_msgs.msg import SegmentationLabels
from geometry_msgs.msg import TransformStamped
from sensor_msgs.msg import CameraInfo, Image
from tf2_msgs.msg import TFMessage

from e2map_llm_bridge import cli
from e2map_llm_bridge.encoders import make_encoder
from e2map_llm_bridge.topo_graph import best_nodes, load_graph

W, H = 8, 6


def _tr(stamp, parent, child, xyz, quat):
    t = TransformStamped()
    t.header.stamp, t.header.frame_id, t.child_frame_id = stamp, parent, child
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = xyz
    r = t.transform.rotation
    r.x, r.y, r.z, r.w = quat
    return t


def _image(stamp, encoding, arr):
    msg = Image()
    msg.header.stamp, msg.header.frame_id = stamp, "camera_optical_frame"
    msg.height, msg.width = arr.shape[:2]
    msg.encoding, msg.step = encoding, arr.strides[0]
    msg.data = arr.tobytes()
    return msg


def _info(stamp):
    info = CameraInfo()
    info.header.stamp, info.header.frame_id = stamp, "camera_optical_frame"
    info.width, info.height = W, H
    info.K = [20.0, 0, W / 2.0, 0, 20.0, H / 2.0, 0, 0, 1]
    return info


def write_route_bag(path, frames=12, step=0.1):
    """The robot drives along +x in ``step`` m steps; the camera sees a sofa for the first half
    of the route and a table after it (the whole image)."""
    labels = SegmentationLabels(ids=[1, 2], labels=["sofa", "table"], names=["sofa_1", "table_1"])
    with rosbag.Bag(path, "w") as bag:
        t0 = rospy.Time(1)
        optical = _tr(t0, "base_link", "camera_optical_frame", (0.1, 0.0, 0.3), (-0.5, 0.5, -0.5, 0.5))
        bag.write("/tf_static", TFMessage(transforms=[optical]), t0)
        for k in range(frames):
            t = rospy.Time(1 + k)
            bag.write("/tf", TFMessage(transforms=[_tr(t, "map", "base_link", (step * k, 1.0, 0.0), (0, 0, 0, 1))]), t)
            bag.write("/camera/depth/camera_info", _info(t), t)
            bag.write("/camera/segmentation/labels", labels, t)
            bag.write("/camera/depth/image_raw", _image(t, "32FC1", np.full((H, W), 1.5, np.float32)), t)
            seg = np.full((H, W), 1 if k < frames // 2 else 2, np.uint16)
            bag.write("/camera/segmentation/image_raw", _image(t, "16UC1", seg), t)


def test_keyframes_every_half_metre_with_robot_poses_and_features(tmp_path, capsys):
    bag = str(tmp_path / "route.bag")
    write_route_bag(bag)
    out = str(tmp_path / "topo")
    assert cli.main(["topo-graph", "--bag", bag, "--out", out, "--spacing", "0.5"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert (summary["nodes"], summary["frames"], summary["skipped"]) == (3, 12, 0)
    g = load_graph(out)
    assert [(n["x"], n["y"], n["yaw"]) for n in g.nodes] == [(0.0, 1.0, 0.0), (0.5, 1.0, 0.0), (1.0, 1.0, 0.0)]
    assert [n["stamp"] for n in g.nodes] == [1.0, 6.0, 11.0]
    assert [(e["a"], e["b"], e["kind"]) for e in g.edges] == [(0, 1, "route"), (1, 2, "route")]
    enc = make_encoder(g.encoder)
    got = best_nodes(g, ["couch", "table"], enc)
    assert got[0].node["id"] == 0 and got[1].node["id"] == 2


def test_camera_poses_when_no_robot_frame_is_given(tmp_path, capsys):
    bag = str(tmp_path / "route.bag")
    write_route_bag(bag, frames=6, step=0.2)
    out = str(tmp_path / "topo")
    assert cli.main(["topo-graph", "--bag", bag, "--out", out, "--robot-frame", ""]) == 0
    capsys.readouterr()
    nodes = load_graph(out).nodes
    assert [n["x"] for n in nodes] == [0.1, 0.7]  # the camera is 0.1 m ahead of base_link
    assert all(abs(n["yaw"]) < 1e-6 for n in nodes)  # its optical axis looks along +x


def test_a_bag_without_camera_topics_is_refused(tmp_path, capsys):
    path = str(tmp_path / "tf_only.bag")
    with rosbag.Bag(path, "w") as bag:
        t = rospy.Time(1)
        bag.write("/tf", TFMessage(transforms=[_tr(t, "map", "base_link", (0, 0, 0), (0, 0, 0, 1))]), t)
    assert cli.main(["topo-graph", "--bag", path, "--out", str(tmp_path / "g")]) == 1
    assert "the bag has no /camera/depth/image_raw" in capsys.readouterr().err
    assert not (tmp_path / "g").exists()
