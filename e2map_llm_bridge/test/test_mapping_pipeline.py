"""The map builder end to end on ray-cast synthetic frames (no simulator): frames -> the C++
core (e2map_mapping) -> an E2Map directory that loads and grounds, with both pixel encoders."""

import math

import numpy as np
import pytest
from onnx_models import write_colour_encoder

from e2map_llm_bridge.config import GroundingSettings
from e2map_llm_bridge.e2map_io import OCC_FREE, OCC_OCCUPIED, OCC_UNKNOWN, load_e2map
from e2map_llm_bridge.encoders import HashingEncoder, make_encoder
from e2map_llm_bridge.errors import ConfigError
from e2map_llm_bridge.grounding import Grounder
from e2map_llm_bridge.map_builder import (
    CORE_KEYS,
    Frame,
    FrameError,
    MapBuilder,
    fill_enclosed_unknown,
    load_mapping_settings,
)
from e2map_llm_bridge.pixel_encoders import LabelPixelEncoder, make_pixel_encoder

W, H, F = 64, 48, 40.0  # image size [px], focal length [px]
BOX = ((2.0, 2.6), (1.7, 2.3), (0.0, 0.6))  # x, y, z ranges [m] of a box on the floor
COLOURS = {1: (40, 200, 40), 2: (230, 30, 30)}  # floor green, box red


def camera_pose(x, y, yaw, z=0.6, pitch=0.25):
    """Optical frame (z forward, x right, y down) of a camera at (x, y, z) looking along yaw."""
    fwd = np.array([math.cos(yaw) * math.cos(pitch), math.sin(yaw) * math.cos(pitch), -math.sin(pitch)])
    right = np.array([math.sin(yaw), -math.cos(yaw), 0.0])
    down = np.cross(fwd, right)
    pose = np.eye(4)
    pose[:3, 0], pose[:3, 1], pose[:3, 2], pose[:3, 3] = right, down, fwd, (x, y, z)
    return pose


def render(pose):
    """Depth along the optical axis, instance ids (1 floor, 2 box) and RGB by ray casting."""
    u, v = np.meshgrid(np.arange(W) + 0.5, np.arange(H) + 0.5)
    rays_cam = np.stack([(u - W / 2) / F, (v - H / 2) / F, np.ones_like(u)], axis=-1)
    rays = rays_cam @ pose[:3, :3].T
    origin = pose[:3, 3]
    t_floor = np.where(rays[..., 2] < -1e-9, -origin[2] / np.minimum(rays[..., 2], -1e-9), np.inf)
    t0 = np.full(u.shape, -np.inf)
    t1 = np.full(u.shape, np.inf)
    for axis, (lo, hi) in enumerate(BOX):
        d = np.where(np.abs(rays[..., axis]) < 1e-12, 1e-12, rays[..., axis])
        a, b = (lo - origin[axis]) / d, (hi - origin[axis]) / d
        t0, t1 = np.maximum(t0, np.minimum(a, b)), np.minimum(t1, np.maximum(a, b))
    t_box = np.where((t1 >= t0) & (t0 > 0), t0, np.inf)
    t = np.minimum(t_floor, t_box)
    ids = np.where(t_box <= t_floor, 2, 1).astype(np.uint16)
    ids[~np.isfinite(t)] = 0
    depth = np.where(np.isfinite(t), t, np.nan).astype(np.float32)  # rays_cam z = 1: t is the depth
    rgb = np.zeros((H, W, 3), np.uint8)
    for k, colour in COLOURS.items():
        rgb[ids == k] = colour
    return depth, ids, rgb


def frames():
    """Views of the box from three sides, from 1.5-2 m away."""
    out = []
    for k, (x, y, yaw) in enumerate([(0.6, 2.0, 0.0), (2.3, 0.4, math.pi / 2), (4.0, 2.0, math.pi), (0.8, 0.6, 0.7)]):
        pose = camera_pose(x, y, yaw)
        depth, ids, rgb = render(pose)
        labels = {1: "floor", 2: "box"}
        out.append(Frame(float(k), depth, (F, F, W / 2, H / 2), pose, rgb, ids, labels))
    return out


def settings(**kw):
    return load_mapping_settings("", dict({"size": [5.0, 4.0], "resolution": 0.1, "octomap_resolution": 0.1}, **kw))


def test_core_keys_are_the_bindings_config_fields():
    import e2map_mapping

    fields = {a for a in dir(e2map_mapping.MapBuilderConfig()) if not a.startswith("_")}
    assert fields - {"validate", "resolution", "origin_x", "origin_y", "width", "height"} == set(CORE_KEYS)


def test_labels_map_of_a_box_has_its_footprint_labels_and_grounding(tmp_path):
    enc = LabelPixelEncoder(text=HashingEncoder(32))
    builder = MapBuilder(settings(), enc)
    for frame in frames():
        builder.add(frame)
    m = builder.save(str(tmp_path / "map"))
    loaded = load_e2map(str(tmp_path / "map"))
    assert loaded.encoder == "test:hashing-encoder-32" and loaded.label_names == ["floor", "box"]
    occ = loaded.occupancy
    box_cells = occ[17:23, 20:26]  # x 2.0-2.6, y 1.7-2.3 at 0.1 m
    assert (box_cells == OCC_OCCUPIED).mean() > 0.9  # faces seen, inside filled
    assert (occ == OCC_OCCUPIED).sum() <= 1.5 * box_cells.size
    assert (occ[17:23, 8:14] == OCC_FREE).all()  # the floor in front of it
    seen = loaded.labels[(occ == OCC_OCCUPIED) & (loaded.labels > 0)]  # the filled inside has no label
    assert np.mean(seen == 2) > 0.9  # label_names[1] = box; a few corner cells mix in the floor
    cluster = Grounder(loaded, HashingEncoder(32), GroundingSettings()).ground("box")
    assert cluster.centroid == pytest.approx((2.3, 2.0), abs=0.15)
    assert m.feature_dim == 32 and len(m.feature_cells) > 200


def test_onnx_map_grounds_colour_words_with_its_own_text_encoder(tmp_path):
    model = write_colour_encoder(str(tmp_path / "colour"), size=(W, H))
    enc = make_pixel_encoder("onnx", model_dir=model)
    builder = MapBuilder(settings(encoder="onnx", encoder_model=model), enc)
    for frame in frames():
        builder.add(frame)
    builder.save(str(tmp_path / "map"))
    loaded = load_e2map(str(tmp_path / "map"))
    assert loaded.encoder.startswith("onnx:")
    text = make_encoder(loaded.encoder)
    g = Grounder(loaded, text, GroundingSettings(neutral_words=["green"]))
    assert g.ground("red").centroid == pytest.approx((2.3, 2.0), abs=0.25)


def test_bad_frames_are_skipped_and_change_nothing(tmp_path):
    builder = MapBuilder(settings(), LabelPixelEncoder(text=HashingEncoder(16)))
    good = frames()[0]
    builder.add(good)
    before = builder.to_e2map()
    bad_pose = Frame(
        1.0, good.depth, good.K, np.full((4, 4), np.nan), None, good.segmentation, good.segmentation_labels
    )
    no_seg = Frame(2.0, good.depth, good.K, good.pose)
    nan_depth = Frame(3.0, np.full_like(good.depth, np.nan), good.K, good.pose, None, good.segmentation, {1: "floor"})
    for frame, message in ((bad_pose, "finite 4x4"), (no_seg, "segmentation")):
        with pytest.raises(FrameError, match=message):
            builder.add(frame)
    stats = builder.add(nan_depth)  # usable, but every pixel is "no return"
    after = builder.to_e2map()
    assert builder.frames == 2 and builder.skipped == 2 and isinstance(stats, dict)
    np.testing.assert_array_equal(before.occupancy, after.occupancy)
    np.testing.assert_array_equal(before.feature_cells, after.feature_cells)
    with pytest.raises(FrameError, match="no frame was integrated"):
        MapBuilder(settings(), LabelPixelEncoder(text=HashingEncoder(16))).save(str(tmp_path / "empty"))
    assert not (tmp_path / "empty").exists()


def test_the_core_validates_its_settings_by_name():
    with pytest.raises(ConfigError, match="max_depth"):
        MapBuilder(settings(min_depth=7.0), LabelPixelEncoder(text=HashingEncoder(16)))
    with pytest.raises(ConfigError, match="free_max_z"):
        MapBuilder(settings(free_max_z=0.0), LabelPixelEncoder(text=HashingEncoder(16)))


def test_fill_enclosed_unknown_fills_the_inside_of_objects_not_unseen_floor():
    occ = np.full((12, 12), OCC_FREE, np.int8)
    occ[2:7, 2:7] = OCC_OCCUPIED  # an object whose inside no ray reached
    occ[3:6, 3:6] = OCC_UNKNOWN
    occ[8:11, 8:11] = OCC_UNKNOWN  # unseen floor among free cells
    out = fill_enclosed_unknown(occ, max_cells=50)
    assert (out[3:6, 3:6] == OCC_OCCUPIED).all()
    assert (out[8:11, 8:11] == OCC_UNKNOWN).all()
    assert (fill_enclosed_unknown(occ, max_cells=4)[3:6, 3:6] == OCC_UNKNOWN).all()  # too large
    occ[4, 2] = OCC_FREE  # a gap in one side: still mostly occupied around it
    assert (fill_enclosed_unknown(occ, max_cells=50)[3:6, 3:6] == OCC_OCCUPIED).all()


def test_cli_grounds_on_an_onnx_map_with_the_maps_own_encoder(tmp_path, capsys):
    import json

    from e2map_llm_bridge import cli

    model = write_colour_encoder(str(tmp_path / "colour"), size=(W, H))
    builder = MapBuilder(settings(encoder="onnx", encoder_model=model), make_pixel_encoder("onnx", model_dir=model))
    for frame in frames():
        builder.add(frame)
    builder.save(str(tmp_path / "map"))
    assert cli.main(["ground", "--map", str(tmp_path / "map"), "red"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["red"]["centroid"] == pytest.approx([2.3, 2.0], abs=0.25)
