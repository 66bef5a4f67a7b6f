"""pytest: the mapping bag recorder (e2map_sim.record_mapping) and the simulator's frames.

A short recording (a few seconds of sim time) read back: topics, shared camera stamps, and
the tf chain map -> odom -> base_link -> camera_link -> camera_optical_frame agrees with
the camera pose MuJoCo renders from.
"""

import math
import os
import sys

import numpy as np
import pytest

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "test", "src"))
sys.path.insert(0, os.path.join(ROOT, "e2map_llm_bridge", "src"))
os.environ.setdefault("MUJOCO_GL", "egl")

pytest.importorskip("mujoco")
rosbag = pytest.importorskip("rosbag")
pytest.importorskip("e2map_msgs.msg")

# the map builder's own reader of these transforms (the bag's consumer)
from e2map_llm_bridge_ros.mapping import transform_matrix as _matrix  # noqa: E402
from e2map_sim import load_world, record_mapping  # noqa: E402
from e2map_sim.route import ROOM_MAPPING_ROUTE, RouteFollower  # noqa: E402
from e2map_sim.sim import Simulator  # noqa: E402

WORLD = os.path.join(ROOT, "config", "worlds", "room.yaml")


@pytest.fixture(scope="module")
def bag_messages(tmp_path_factory):
    out = tmp_path_factory.mktemp("rec") / "mapping.bag"
    assert record_mapping.main(["--out", str(out), "--duration-limit", "6", "--quiet"]) == 0
    assert not os.path.exists(str(out) + ".part")
    msgs = {}
    with rosbag.Bag(str(out)) as bag:
        for topic, msg, t in bag.read_messages():
            msgs.setdefault(topic, []).append((msg, t))
    return msgs


def test_bag_has_the_topics_at_their_rates(bag_messages):
    for topic in (
        "/clock",
        "/tf",
        "/tf_static",
        "/odom",
        "/ground_truth/odom",
        "/scan",
        "/camera/rgb/image_raw",
        "/camera/rgb/camera_info",
        "/camera/depth/image_raw",
        "/camera/depth/camera_info",
        "/camera/segmentation/image_raw",
        "/camera/segmentation/labels",
    ):
        assert topic in bag_messages, topic
    assert len(bag_messages["/camera/rgb/image_raw"]) == 30  # 6 s at 5 Hz
    assert len(bag_messages["/scan"]) == 60  # 10 Hz
    assert len(bag_messages["/clock"]) == 600  # 100 Hz
    depth = bag_messages["/camera/depth/image_raw"][0][0]
    assert (depth.encoding, depth.width, depth.height) == ("32FC1", 160, 120)
    assert bag_messages["/camera/segmentation/image_raw"][0][0].encoding == "16UC1"
    labels = bag_messages["/camera/segmentation/labels"][0][0]
    assert dict(zip(labels.names, labels.labels))["chair"] == "chair"
    assert "floor" in labels.labels and "wall" in labels.labels


def test_camera_messages_of_one_tick_share_a_stamp(bag_messages):
    for topic in ("/camera/depth/image_raw", "/camera/rgb/camera_info", "/camera/segmentation/image_raw"):
        stamps = [m.header.stamp for m, _ in bag_messages[topic]]
        assert stamps == [m.header.stamp for m, _ in bag_messages["/camera/rgb/image_raw"]]
    info = bag_messages["/camera/rgb/camera_info"][0][0]
    assert info.K[2] == pytest.approx(79.5) and info.K[5] == pytest.approx(59.5)
    tf_stamps = {m.transforms[0].header.stamp for m, _ in bag_messages["/tf"]}
    assert all(m.header.stamp in tf_stamps for m, _ in bag_messages["/camera/rgb/image_raw"])


def test_tf_chain_is_the_rendered_camera_pose(bag_messages):
    static = {t.child_frame_id: _matrix(t) for t in bag_messages["/tf_static"][0][0].transforms}
    last = bag_messages["/tf"][-1][0]
    dyn = {t.child_frame_id: _matrix(t) for t in last.transforms}
    t_map_opt = dyn["odom"] @ dyn["base_link"] @ static["camera_link"] @ static["camera_optical_frame"]
    truth = bag_messages["/ground_truth/odom"][-1][0].pose.pose
    sim = Simulator(load_world(WORLD))
    q = truth.orientation
    yaw = 2 * math.atan2(q.z, q.w)
    for adr, v in zip(sim._qadr, (truth.position.x, truth.position.y, yaw)):
        sim.data.qpos[adr] = v
    sim.set_joint_position("door_hinge", 0.0)  # runs mj_forward
    cam = sim.model.camera("camera").id
    rot = sim.data.cam_xmat[cam].reshape(3, 3) @ np.diag([1.0, -1.0, -1.0])  # MuJoCo camera -> optical
    np.testing.assert_allclose(t_map_opt[:3, 3], sim.data.cam_xpos[cam], atol=1e-6)
    np.testing.assert_allclose(t_map_opt[:3, :3], rot, atol=1e-6)
    sim.close()


def test_mapping_route_stays_in_free_space_and_sees_every_object():
    world = load_world(WORLD)
    sim = Simulator(world)
    follower = RouteFollower(ROOM_MAPPING_ROUTE, world.robot.start[:2], world.robot.v_max, world.robot.w_max)
    coverage = record_mapping.Coverage(sim)
    touched, ticks = set(), 0
    while not follower.done() and sim.time < 180.0:
        sim.set_cmd_vel(*follower.command(tuple(sim.pose())))
        sim.step(0.05)
        ticks += 1
        touched |= {c.body for c in sim.contacts()}
        if ticks % 20 == 0:  # a frame per second of sim time
            coverage.add(sim.render()["segmentation"])
    assert follower.done()
    assert sim.time < 120.0
    assert touched == set()
    seen = coverage.summary()
    # every object (and every wall) shows in several frames, most from more than one side
    assert all(frames >= 4 for frames, _ in seen.values()), seen
    assert sum(sides >= 2 for _, sides in seen.values()) >= len(seen) - 2, seen
    sim.close()


def _lookup(tf_msgs, stamp):
    """{child: 4x4} of the /tf message at exactly that stamp."""
    for msg, _ in tf_msgs:
        if msg.transforms[0].header.stamp == stamp:
            return {t.child_frame_id: _matrix(t) for t in msg.transforms}
    raise KeyError(stamp)


def test_depth_back_projected_through_tf_lands_on_the_segmented_objects(bag_messages):
    world = load_world(WORLD)
    static = {t.child_frame_id: _matrix(t) for t in bag_messages["/tf_static"][0][0].transforms}
    labels = bag_messages["/camera/segmentation/labels"][0][0]
    name_of = dict(zip(labels.ids, labels.names))
    checked = set()
    for (depth_msg, _), (seg_msg, _), (info, _) in zip(
        bag_messages["/camera/depth/image_raw"],
        bag_messages["/camera/segmentation/image_raw"],
        bag_messages["/camera/rgb/camera_info"],
    ):
        h, w = depth_msg.height, depth_msg.width
        depth = np.frombuffer(depth_msg.data, dtype=np.float32).reshape(h, w)
        seg = np.frombuffer(seg_msg.data, dtype=np.uint16).reshape(h, w)
        dyn = _lookup(bag_messages["/tf"], depth_msg.header.stamp)
        t_map_opt = dyn["odom"] @ dyn["base_link"] @ static["camera_link"] @ static["camera_optical_frame"]
        fx, cx, fy, cy = info.K[0], info.K[2], info.K[4], info.K[5]
        v, u = np.nonzero(np.isfinite(depth) & (seg > 0))
        z = depth[v, u].astype(float)
        pts = np.stack([(u - cx) / fx * z, (v - cy) / fy * z, z, np.ones_like(z)])
        xyz = (t_map_opt @ pts)[:3].T
        for iid in np.unique(seg[v, u]):
            name = name_of[int(iid)]
            if name in ("floor", "robot"):
                continue
            obj = world.object(name)
            p = xyz[seg[v, u] == iid]
            lo = np.min(obj.footprint(), axis=0) - 0.02 - obj.visual_margin
            hi = np.max(obj.footprint(), axis=0) + 0.02 + obj.visual_margin
            inside = np.all((p[:, :2] >= lo) & (p[:, :2] <= hi), axis=1)
            inside &= (p[:, 2] >= obj.z - 0.02) & (p[:, 2] <= obj.z + obj.size[2] + 0.02)
            assert inside.mean() > 0.99, name
            checked.add(name)
    assert len(checked) >= 4
