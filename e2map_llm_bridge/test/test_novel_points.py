"""The object points of an event (novel_points) and the update request they go into."""

import math

import numpy as np
import pytest

from e2map_llm_bridge.errors import ConfigError
from e2map_llm_bridge.evaluator import Emotion
from e2map_llm_bridge.novel_points import (
    Grid,
    clusters,
    distance_to_occupied,
    scan_to_points,
    select_novel_points,
    transform_points,
)
from e2map_llm_bridge.reflection import ReflectionPipeline, UpdateReply, build_update_request
from e2map_llm_bridge.settings import ReflectionSettings, settings_from_mapping

RES = 0.05


def room(width=60, height=60):
    """A 3 m x 3 m grid with a wall along row 10 (y in [0.5, 0.55] m)."""
    data = np.zeros((height, width), dtype=np.int8)
    data[10, :] = 100
    return Grid(width, height, RES, 0.0, 0.0, data.ravel().tolist())


def test_scan_to_points_drops_invalid_returns():
    pts = scan_to_points([1.0, float("inf"), float("nan"), 0.01, 2.0], 0.0, math.pi / 2, 0.05, 10.0)
    np.testing.assert_allclose(pts, [[1.0, 0.0], [2.0 * math.cos(2 * math.pi), 2.0 * math.sin(2 * math.pi)]], atol=1e-9)


def test_transform_points_rotates_then_translates():
    out = transform_points([[1.0, 0.0], [0.0, 2.0]], 1.0, 2.0, math.pi / 2)
    np.testing.assert_allclose(out, [[1.0, 3.0], [-1.0, 2.0]], atol=1e-12)


def test_distance_to_occupied_measures_to_the_cell_square():
    g = room()
    d = distance_to_occupied([[1.0, 0.52], [1.0, 0.60], [1.0, 0.70], [1.0, 2.0]], g, 0.2)
    assert d[0] == 0.0  # inside a wall cell
    assert d[1] == pytest.approx(0.05)  # 0.05 m above the wall's top edge (y = 0.55)
    assert d[2] == pytest.approx(0.15)
    assert math.isinf(d[3])  # farther than the search distance


def test_points_near_the_wall_are_explained_the_sign_is_not():
    g = room()
    wall = [[x, 0.56] for x in np.arange(0.2, 2.8, 0.05)]  # the mapped wall, 1 cm off: explained
    sign = [[1.5 + dx, 1.5] for dx in (-0.1, -0.05, 0.0, 0.05, 0.1)]  # a danger sign in open space
    far = [[0.3, 2.5]]  # unexplained but far from the event
    pts = np.array(wall + sign + far)
    got = select_novel_points(pts, g, centre=(1.5, 1.45), radius=0.6, tolerance=0.1)
    np.testing.assert_allclose(got, sign)


def test_tolerance_decides_what_the_map_explains():
    g = room()
    pts = [[1.0, 0.62], [1.0, 0.70]]  # 0.07 m and 0.15 m from the wall's edge
    np.testing.assert_allclose(select_novel_points(pts, g, centre=(1.0, 0.6), tolerance=0.1), [[1.0, 0.70]])
    np.testing.assert_allclose(select_novel_points(pts, g, centre=(1.0, 0.6), tolerance=0.05), pts)


def test_points_outside_the_grid_or_not_finite_are_dropped():
    g = room()
    pts = [[-0.2, 1.0], [1.0, 3.5], [float("nan"), 1.0], [1.0, 1.0]]
    np.testing.assert_allclose(select_novel_points(pts, g, centre=(1.0, 1.0)), [[1.0, 1.0]])


def test_without_a_position_the_cluster_nearest_the_robot_is_kept():
    g = room()
    near = [[1.0 + 0.05 * k, 1.2] for k in range(4)]  # one object 0.4 m from the robot
    other = [[2.2 + 0.05 * k, 2.0] for k in range(4)]  # another, farther
    got = select_novel_points(np.array(other + near), g, centre=None, robot=(1.0, 0.8))
    np.testing.assert_allclose(got, near)
    assert len(select_novel_points(np.array(near), g, centre=None, robot=None)) == 0


def test_clusters_link_points_closer_than_the_gap():
    ids = clusters([[0.0, 0.0], [0.1, 0.0], [0.2, 0.0], [1.0, 0.0]], 0.15)
    assert ids[0] == ids[1] == ids[2] != ids[3]


EMO = Emotion(3, 3, "a", "b", "m")
ROBOT = {"x": 1.0, "y": 1.0, "yaw": 0.0}


def test_persistent_events_carry_the_label_and_the_points():
    ev = {
        "event_type": "danger_sign",
        "object": "danger sign",
        "robot_pose": ROBOT,
        "object_position": {"x": 1.5, "y": 1.5},
    }
    req = build_update_request(ev, EMO, use_object=True, object_points=np.array([[1.5, 1.5], [1.55, 1.5]]))
    assert req["object"] == "danger sign"
    assert req["object_points"] == [[1.5, 1.5], [1.55, 1.5]]
    assert req["anchor"] is None


def test_transient_events_carry_the_anchor_and_no_label():
    ev = {
        "event_type": "human_appeared",
        "object": "person",
        "robot_pose": ROBOT,
        "object_position": {"x": 2.0, "y": 0.5},
    }
    req = build_update_request(ev, EMO, use_object=True, object_points=[[2.0, 0.5]])
    assert (req["object"], req["anchor"], req["object_points"]) == ("", {"x": 2.0, "y": 0.5}, [])
    no_pos = build_update_request(dict(ev, object_position=None), EMO, use_object=True)
    assert no_pos["anchor"] is None


def test_event_types_are_configurable():
    ev = {"event_type": "door_opened", "object": "door", "robot_pose": ROBOT, "object_position": {"x": 2.0, "y": 0.5}}
    req = build_update_request(
        ev, EMO, use_object=True, object_points=[[2.0, 0.5]], persistent_types=("door_opened",), transient_types=()
    )
    assert (req["object"], req["anchor"], req["object_points"]) == ("door", None, [[2.0, 0.5]])


def test_pipeline_sends_the_points_of_a_persistent_event():
    sent = []

    def server(req):
        sent.append(req)
        return UpdateReply(True, 5, "ok")

    p = ReflectionPipeline(use_object=True)
    ev = {"event_type": "collision", "object": "box", "robot_pose": ROBOT, "stamp": 3.0}
    assert p.is_persistent(ev) and not p.is_persistent(dict(ev, event_type="door_opened"))
    out = p.run(ev, [], server, object_points=[[1.2, 1.0]])
    assert out.map_updated
    assert sent[0]["object"] == "box" and sent[0]["object_points"] == [[1.2, 1.0]]


def test_settings_take_lists_of_event_types():
    s, _ = settings_from_mapping(ReflectionSettings, {"persistent_event_types": ["danger_sign"]})
    assert s.persistent_event_types == ["danger_sign"]
    assert ReflectionSettings().transient_event_types == ["human_appeared", "door_opened"]
    with pytest.raises(ConfigError):
        settings_from_mapping(ReflectionSettings, {"persistent_event_types": "danger_sign"})
    with pytest.raises(ConfigError):
        settings_from_mapping(ReflectionSettings, {"transient_event_types": ["danger_sign", "door_opened"]})
    with pytest.raises(ConfigError):
        settings_from_mapping(ReflectionSettings, {"novel_point_radius": 0.0})
