"""pytest: the world file (config/worlds/room.yaml) and its 2-D rasters (e2map_sim.world, .raster)."""

import copy
import json
import os
import re
import sys

import numpy as np
import pytest
import yaml

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "test", "src"))

from e2map_sim import WorldError, load_world, write_ground_truth  # noqa: E402
from e2map_sim.raster import rasterize  # noqa: E402
from e2map_sim.world import world_from_dict  # noqa: E402

WORLD = os.path.join(ROOT, "config", "worlds", "room.yaml")
ROOM = os.path.join(ROOT, "config", "maps", "room")


@pytest.fixture(scope="module")
def raw():
    with open(WORLD) as fh:
        return yaml.safe_load(fh)


def test_room_keeps_the_sample_objects():
    world = load_world(WORLD)
    assert world.object("chair").center == (3.2, 3.2)
    assert world.object("chair").size[:2] == (0.5, 0.5)
    assert world.object("shelf").center == (0.5, 0.6)
    assert world.object("microwave").z >= world.object("counter").size[2] - 1e-9
    assert world.object("door").hinge is not None
    labels = {o.label for o in world.objects}
    for label in ("wall", "door", "picture", "table", "chair", "sofa", "refrigerator", "microwave", "counter"):
        assert label in labels
    assert world.robot.start == (1.0, 1.5, 0.0)


@pytest.mark.parametrize(
    "path, value, needle",
    [
        (("robot", "limits", "v"), -1.0, "robot.limits.v"),
        (("robot", "camera", "fovy"), "wide", "robot.camera.fovy"),
        (("objects", 3, "size"), [1.0, 2.0], "objects[3].size"),
        (("objects", 4, "name"), "wall_top", "objects[4].name"),
        (("robot", "start", "x"), 20.0, "robot.start"),
        (("robot", "laser", "range_max"), 0.05, "robot.laser.range_max"),
    ],
)
def test_bad_values_name_the_key(raw, path, value, needle):
    data = copy.deepcopy(raw)
    node = data
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    with pytest.raises(WorldError, match="'%s" % re.escape(needle)):
        world_from_dict(data, "w.yaml")


def test_missing_key_and_missing_file(raw, tmp_path):
    data = copy.deepcopy(raw)
    del data["robot"]["camera"]
    with pytest.raises(WorldError, match="'robot.camera' is missing"):
        world_from_dict(data, "w.yaml")
    with pytest.raises(WorldError, match="cannot read"):
        load_world(str(tmp_path / "none.yaml"))


def test_footprint_of_a_rotated_box():
    world = world_from_dict(
        {
            "size": [4, 4],
            "objects": [{"name": "b", "label": "box", "center": [2, 2], "size": [2, 1, 1], "yaw": 1.5707963267948966}],
            "robot": yaml.safe_load(open(WORLD))["robot"],
        }
    )
    fp = world.object("b").footprint()
    assert fp.shape == (4, 2)
    np.testing.assert_allclose(sorted(fp[:, 0]), [1.5, 1.5, 2.5, 2.5], atol=1e-9)
    np.testing.assert_allclose(sorted(fp[:, 1]), [1.0, 1.0, 3.0, 3.0], atol=1e-9)


def test_ground_truth_json(tmp_path):
    world = load_world(WORLD)
    out = tmp_path / "gt" / "ground_truth.json"
    write_ground_truth(world, str(out))
    gt = json.loads(out.read_text())
    chair = [o for o in gt["objects"] if o["label"] == "chair"][0]
    assert chair["centre"] == [3.2, 3.2]
    np.testing.assert_allclose(np.min(chair["footprint"], axis=0), [2.95, 2.95])
    assert len(gt["objects"]) == len(world.objects)
    assert os.listdir(str(out.parent)) == ["ground_truth.json"]  # no temporary left behind


def _read_pgm(path):
    with open(path, "rb") as fh:
        data = fh.read()
    w, h = 160, 160
    return np.frombuffer(data[-w * h :], dtype=np.uint8).reshape(h, w)


def test_committed_sample_map_is_the_raster_of_the_world():
    world = load_world(WORLD)
    occ, labels = rasterize(world, 0.05)
    np.testing.assert_array_equal(_read_pgm(os.path.join(ROOM, "room.pgm")), np.where(occ[::-1] > 0, 0, 254))
    np.testing.assert_array_equal(_read_pgm(os.path.join(ROOM, "labels.pgm")), labels[::-1])
    with open(os.path.join(ROOM, "objects.yaml")) as fh:
        scene = yaml.safe_load(fh)
    assert scene["label_names"] == world.labels
    assert [o["body"] for o in scene["objects"]] == [o.name for o in world.objects]


def test_raster_cells_follow_the_footprints():
    world = load_world(WORLD)
    occ, labels = rasterize(world, 0.05)
    chair = world.labels.index("chair") + 1
    iy, ix = np.nonzero(labels == chair)
    assert (ix.min(), ix.max(), iy.min(), iy.max()) == (59, 68, 59, 68)
    # the microwave stands on the counter and is drawn on top of it
    micro = world.labels.index("microwave") + 1
    assert labels[int(7.7 / 0.05), int(6.4 / 0.05)] == micro
    assert occ[int(1.5 / 0.05), int(1.0 / 0.05)] == 0  # the start pose is free
