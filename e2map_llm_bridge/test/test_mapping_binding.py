"""The e2map_mapping Python module (pybind11 binding of e2map_core's map builder).

Built by e2map_core into the devel space; skipped only when that module is not built.
"""

import numpy as np
import pytest

m = pytest.importorskip("e2map_mapping")

W, H = 80, 60
FX = FY = 0.5 * W / np.tan(np.radians(40.0))
BOX_LO, BOX_HI = np.array([3.0, 1.5, 0.0]), np.array([3.5, 2.5, 0.6])


def camera_pose(x, y, z, yaw, pitch):
    """T_map_optical of a camera at (x, y, z) heading yaw, pitched down by pitch [rad]."""
    f = np.array([np.cos(yaw) * np.cos(pitch), np.sin(yaw) * np.cos(pitch), -np.sin(pitch)])
    r = np.array([np.sin(yaw), -np.cos(yaw), 0.0])
    t = np.eye(4)
    t[:3, 0], t[:3, 1], t[:3, 2], t[:3, 3] = r, np.cross(f, r), f, (x, y, z)
    return t


def render(pose, box=True):
    """Depth (NaN = no hit) and ids (1 floor, 2 box) of a floor with an optional box."""
    u, v = np.meshgrid(np.arange(W), np.arange(H))
    rays = np.stack([(u - W / 2) / FX, (v - H / 2) / FY, np.ones_like(u, dtype=float)], -1) @ pose[:3, :3].T
    o = pose[:3, 3]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(rays[..., 2] < 0, -o[2] / rays[..., 2], np.inf)
        ids = np.where(np.isfinite(t), 1, 0)
        if box:
            a, b = (BOX_LO - o) / rays, (BOX_HI - o) / rays
            t0 = np.maximum(np.minimum(a, b).max(-1), 0.0)
            t1 = np.maximum(a, b).min(-1)
            hit = (t0 <= t1) & (t0 > 0) & (t0 < t)
            t, ids = np.where(hit, t0, t), np.where(hit, 2, ids)
    depth = np.where(np.isfinite(t), t, np.nan).astype(np.float32)
    return depth, ids.astype(np.uint16)


VIEWS = [
    camera_pose(1.8, 2.0, 1.5, 0.0, 0.6),
    camera_pose(3.25, 0.4, 1.5, np.pi / 2, 0.6),
    camera_pose(3.25, 3.6, 1.5, -np.pi / 2, 0.6),
    camera_pose(4.7, 2.0, 1.5, np.pi, 0.6),
]


@pytest.fixture()
def intrinsics():
    return m.CameraIntrinsics(W, H, FX, FY, W / 2, H / 2)


def test_shapes_and_stats(intrinsics):
    cfg = m.MapBuilderConfig()
    cfg.width, cfg.height = 100, 90
    b = m.MapBuilder(cfg, 3)
    depth, ids = render(VIEWS[0])
    depth[0, :5] = np.nan
    table = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32)
    # float64 depth and int32 ids are converted
    st = b.integrate(depth.astype(np.float64), intrinsics, VIEWS[0], ids=ids.astype(np.int32), table=table)
    for key in ("points", "points_filtered", "cells_updated", "skipped_nan", "skipped_range", "feature_points"):
        assert key in st
    assert st["skipped_nan"] >= 5
    assert st["points"] + st["skipped_nan"] + st["skipped_range"] == W * H
    occ = b.occupancy()
    assert occ.shape == (90, 100) and occ.dtype == np.int8
    assert set(np.unique(occ)) <= {-1, 0, 100}
    cells, feats = b.features()
    assert cells.dtype == np.int32 and feats.dtype == np.float32
    assert feats.shape == (cells.size, 3) and cells.size > 0
    assert np.all(np.diff(cells) > 0)
    labels = b.label_ids()
    assert labels.shape == (90, 100) and labels.dtype == np.uint16
    assert set(np.unique(labels.ravel()[cells])) <= {1, 2}
    b.reset()
    assert b.features()[0].size == 0 and np.all(b.occupancy() == -1)


def test_box_frames_occupy_the_box_footprint(intrinsics):
    b = m.MapBuilder(m.MapBuilderConfig(), 3)
    table = np.eye(3, dtype=np.float32)
    for pose in VIEWS:
        depth, ids = render(pose)
        b.integrate(depth, intrinsics, pose, ids=ids, table=table)
    occ = b.occupancy()
    iy, ix = np.nonzero(occ == 100)
    x, y = (ix + 0.5) * 0.05, (iy + 0.5) * 0.05  # cell centres, row iy = 0 at the origin
    assert x.size > 0
    assert np.all((x > 2.95) & (x < 3.55) & (y > 1.45) & (y < 2.55))
    assert np.all(occ[31:49, 61:69] == 100)  # the box's inner cells
    assert occ[40, 50] == 0  # free floor in front of it (x = 2.5, y = 2.0)
    assert b.label_ids()[40, 65] == 2
    cells, feats = b.features()
    row = np.searchsorted(cells, 40 * 160 + 65)
    assert cells[row] == 40 * 160 + 65 and feats[row, 2] > 0.5


def test_dense_features(intrinsics):
    b = m.MapBuilder(m.MapBuilderConfig(), 2)
    depth, _ = render(VIEWS[0], box=False)
    features = np.zeros((6, 8, 2), np.float32)
    features[..., 0] = 1.0
    b.integrate(depth, intrinsics, VIEWS[0], features=features)
    _, feats = b.features()
    assert feats.shape[0] > 0 and np.allclose(feats, [1.0, 0.0])


def test_bad_input_raises_value_error_and_changes_nothing(intrinsics):
    b = m.MapBuilder(m.MapBuilderConfig(), 3)
    depth, ids = render(VIEWS[0])
    table = np.eye(3, dtype=np.float32)
    b.integrate(depth, intrinsics, VIEWS[0], ids=ids, table=table)
    occ, (cells, feats) = b.occupancy(), b.features()
    skewed = VIEWS[0].copy()
    skewed[:3, :3] *= 1.2
    nan_pose = VIEWS[0].copy()
    nan_pose[0, 3] = np.nan
    cases = [
        ("intrinsics", dict(depth=depth[:, :-1])),
        ("ids image", dict(ids=ids[:-1], table=table)),
        ("table", dict(ids=ids, table=table[:, :2])),
        ("table has only", dict(ids=ids + 5, table=table)),
        ("not rigid", dict(T_map_optical=skewed)),
        ("not finite", dict(T_map_optical=nan_pose)),
        ("4 x 4", dict(T_map_optical=np.eye(3))),
        ("without a table", dict(ids=ids)),
        ("channels", dict(features=np.zeros((4, 4, 5), np.float32))),
        ("2-D", dict(depth=depth[None])),
        ("millimetres", dict(depth=(depth * 1000).astype(np.uint16))),
        ("integer", dict(ids=ids.astype(np.float32), table=table)),
        ("65535", dict(ids=np.full(ids.shape, -1, np.int32), table=table)),
    ]
    for needle, kwargs in cases:
        args = dict(depth=depth, K=intrinsics, T_map_optical=VIEWS[0])
        args.update(kwargs)
        with pytest.raises(ValueError, match=needle):
            b.integrate(**args)
    bad_k = m.CameraIntrinsics(W, H, float("nan"), FY, W / 2, H / 2)
    with pytest.raises(ValueError, match="fx"):
        b.integrate(depth, bad_k, VIEWS[0])
    assert b.frames == 1
    np.testing.assert_array_equal(b.occupancy(), occ)
    np.testing.assert_array_equal(b.features()[0], cells)
    np.testing.assert_array_equal(b.features()[1], feats)
    cfg = m.MapBuilderConfig()
    cfg.prob_hit = 0.3
    with pytest.raises(ValueError, match="prob_hit"):
        m.MapBuilder(cfg, 0)
    with pytest.raises(ValueError, match="feature_dim 0"):
        m.MapBuilder(m.MapBuilderConfig(), 0).integrate(depth, intrinsics, VIEWS[0], ids=ids, table=table)
