"""E2Map directory format v1: numpy round trip, map_server compatibility, damaged files."""

import os

import numpy as np
import pytest
import yaml

from e2map_llm_bridge.defaults import SIGMA0
from e2map_llm_bridge.e2map_io import E2Map, initial_emotion, load_e2map, load_map_server_yaml, read_pgm, save_e2map
from e2map_llm_bridge.errors import MapFormatError


def small_map(feature_dim=4):
    h, w = 6, 8
    occ = np.zeros((h, w), dtype=np.int8)
    occ[0, :] = 100  # bottom row (iy = 0) occupied
    occ[5, 7] = -1  # one unknown cell at the top right
    occ[3, 2] = 100
    rng = np.random.RandomState(1)
    cells = np.array([0, 5, 17, 26, 40], dtype=np.int32)
    feats = rng.normal(size=(cells.size, feature_dim)).astype(np.float16)
    labels = np.zeros((h, w), dtype=np.uint16)
    labels[3, 2] = 2
    return E2Map(
        resolution=0.05,
        width=w,
        height=h,
        occupancy=occ,
        origin=[1.0, -2.0, 0.0],
        features=feats,
        feature_cells=cells,
        encoder="test:hashing-encoder-4",
        labels=labels,
        label_names=["wall", "chair"],
    )


def test_round_trip_preserves_everything(tmp_path):
    m = small_map()
    d = str(tmp_path / "m")
    save_e2map(m, d)
    assert sorted(os.listdir(d)) == [
        "e2map.yaml",
        "emotion.npy",
        "emotion_cells.npy",
        "feature_cells.npy",
        "features.npy",
        "labels.npy",
        "occupancy.pgm",
        "occupancy.yaml",
    ]
    r = load_e2map(d)
    assert (r.width, r.height, r.resolution, r.origin) == (8, 6, 0.05, [1.0, -2.0, 0.0])
    np.testing.assert_array_equal(r.occupancy, m.occupancy)
    np.testing.assert_array_equal(np.asarray(r.features), m.features)
    np.testing.assert_array_equal(r.feature_cells, m.feature_cells)
    np.testing.assert_array_equal(r.labels, m.labels)
    assert r.label_names == ["wall", "chair"]
    assert r.encoder == "test:hashing-encoder-4"
    assert isinstance(r.features, np.memmap)
    # emotion initialised: 9 occupied cells, sigma0 each, w = 1 / N_val
    assert r.emotion_cells.tolist() == [0, 1, 2, 3, 4, 5, 6, 7, 26]
    np.testing.assert_allclose(r.emotion[:, :2], SIGMA0, rtol=1e-6)
    assert not any(f.endswith(".tmp") for f in os.listdir(d))


def test_files_follow_the_contract(tmp_path):
    d = str(tmp_path / "m")
    save_e2map(small_map(), d)
    h = yaml.safe_load(open(os.path.join(d, "e2map.yaml")))
    assert h["format"] == "e2map" and h["version"] == 1 and h["feature_dim"] == 4
    assert h["emotion"]["temperature"] == 0.05 and h["emotion"]["neighbours"] == 3
    a = np.load(os.path.join(d, "features.npy"))
    assert a.dtype == np.dtype("<f2") and a.flags.c_contiguous
    assert np.load(os.path.join(d, "emotion_cells.npy")).dtype == np.dtype("<i4")
    assert np.load(os.path.join(d, "labels.npy")).dtype == np.dtype("<u2")
    # PGM: first row is the top of the map (iy = 5); bottom row occupied (0), unknown 205
    img = read_pgm(os.path.join(d, "occupancy.pgm"))
    assert img.shape == (6, 8)
    assert img[5].tolist() == [0] * 8
    assert img[0, 7] == 205 and img[0, 0] == 254
    # a map_server reader gets the same occupancy back
    g = load_map_server_yaml(os.path.join(d, "occupancy.yaml"))
    np.testing.assert_array_equal(g.occupancy, small_map().occupancy)


def test_initial_emotion_counts_reaching_gaussians():
    # sigma0 = sqrt(8) cells, threshold 1e-4: a Gaussian reaches cells with d^2 < 16 ln(1/(16 pi 1e-4))
    # = 84.67 cells^2, i.e. within 9.2 cells. Two cells 9 apart see each other, 10 apart do not.
    occ = np.zeros((1, 30), dtype=np.int8)
    occ[0, [0, 9, 19]] = 100
    cells, params = initial_emotion(occ, 0.05)
    assert cells.tolist() == [0, 9, 19]
    np.testing.assert_allclose(params[:, 2], [0.5, 0.5, 1.0])


def test_features_absent_when_dim_zero(tmp_path):
    m = small_map()
    m.features = None
    m.feature_cells = None
    d = str(tmp_path / "m")
    save_e2map(m, d)
    assert not os.path.exists(os.path.join(d, "features.npy"))
    r = load_e2map(d)
    assert r.features is None and r.feature_dim == 0


@pytest.fixture
def saved(tmp_path):
    d = str(tmp_path / "m")
    save_e2map(small_map(), d)
    return d


def _truncate(path, nbytes):
    data = open(path, "rb").read()
    open(path, "wb").write(data[:-nbytes])


def _rewrite_header(d, **changes):
    p = os.path.join(d, "e2map.yaml")
    h = yaml.safe_load(open(p))
    h.update(changes)
    yaml.safe_dump(h, open(p, "w"))


@pytest.mark.parametrize(
    "damage,needle",
    [
        (lambda d: os.remove(os.path.join(d, "e2map.yaml")), "header missing"),
        (lambda d: open(os.path.join(d, "e2map.yaml"), "w").write("format: [unclosed"), "unreadable header"),
        (lambda d: _rewrite_header(d, format="gridmap"), "format must be 'e2map'"),
        (lambda d: _rewrite_header(d, version=3), "unsupported version 3"),
        (lambda d: _rewrite_header(d, width=9), "occupancy image is 8x6, header says 9x6"),
        (lambda d: _rewrite_header(d, feature_dim=5), "features.npy: shape (5, 4), expected ('M', 5)"),
        (lambda d: _rewrite_header(d, origin=[1.0, -2.0, 0.5]), "its yaw must be 0"),
        (lambda d: _rewrite_header(d, origin=[1.0, -2.5, 0.0]), "resolution/origin (0.05, [1.0, -2.0, 0.0]) differ"),
        (lambda d: _rewrite_header(d, resolution=0.1), "differ from the header"),
        (lambda d: _rewrite_header(d, origin=[1.0]), "origin must have 2 or 3 numbers, got 1"),
        (
            lambda d: (
                _rewrite_header(d, label_names=None)
                or os.remove(os.path.join(d, "labels.npy"))
                or _rewrite_header(d, label_names=["wall"])
            ),
            "labels.npy: file missing",
        ),
        (lambda d: os.remove(os.path.join(d, "emotion.npy")), "emotion_cells.npy present without emotion.npy"),
        (
            lambda d: np.save(os.path.join(d, "emotion_cells.npy"), np.arange(9, dtype=np.int32)),
            "must list exactly the 9 occupied cells",
        ),
        (
            lambda d: np.save(os.path.join(d, "emotion.npy"), -np.ones((9, 3), np.float32)),
            "sigmas must be finite and > 0",
        ),
        (
            lambda d: np.save(os.path.join(d, "emotion.npy"), np.full((9, 3), np.nan, np.float32)),
            "sigmas must be finite",
        ),
        (lambda d: open(os.path.join(d, "features.npy"), "ab").write(b"\0\0"), "2 extra bytes after the array"),
        (lambda d: _truncate(os.path.join(d, "features.npy"), 6), "truncated"),
        (
            lambda d: open(os.path.join(d, "features.npy"), "wb").write(b"\x93NUMPY garbage"),
            "features.npy: not a readable",
        ),
        (lambda d: np.save(os.path.join(d, "features.npy"), np.zeros((5, 4), np.float32)), "dtype float32, expected"),
        (
            lambda d: np.save(os.path.join(d, "feature_cells.npy"), np.array([0, 5, 17, 40], np.int32)),
            "shape (4,), expected (5,)",
        ),
        (
            lambda d: np.save(os.path.join(d, "feature_cells.npy"), np.array([0, 17, 5, 26, 40], np.int32)),
            "sorted ascending",
        ),
        (
            lambda d: np.save(os.path.join(d, "feature_cells.npy"), np.array([0, 5, 17, 26, 48], np.int32)),
            "out of range [0, 48)",
        ),
        (lambda d: np.save(os.path.join(d, "emotion.npy"), np.zeros((9, 2), np.float32)), "emotion.npy: shape (9, 2)"),
        (lambda d: np.save(os.path.join(d, "labels.npy"), np.full((6, 8), 3, np.uint16)), "labels use id 3 but only 2"),
        (lambda d: open(os.path.join(d, "occupancy.pgm"), "wb").write(b"P5\n8 6\n255\n\x00\x00"), "PGM data truncated"),
        (lambda d: os.remove(os.path.join(d, "occupancy.pgm")), "occupancy.pgm"),
    ],
)
def test_damaged_maps_are_refused_naming_the_problem(saved, damage, needle):
    damage(saved)
    with pytest.raises(MapFormatError) as e:
        load_e2map(saved)
    assert needle in e.value.message


def test_emotion_arrays_may_be_omitted(saved):
    os.remove(os.path.join(saved, "emotion.npy"))
    os.remove(os.path.join(saved, "emotion_cells.npy"))
    r = load_e2map(saved)
    assert r.emotion_cells.tolist() == [0, 1, 2, 3, 4, 5, 6, 7, 26]
    np.testing.assert_allclose(r.emotion[:, :2], SIGMA0, rtol=1e-6)


def test_optional_and_null_header_keys(saved):
    _rewrite_header(saved, frame_id=None, encoder=None, emotion=None, origin=[1.0, -2.0])
    r = load_e2map(saved)
    assert (r.frame_id, r.encoder, r.origin) == ("map", "", [1.0, -2.0, 0.0])
    assert r.emotion_params["score_max"] == 6.0 and r.emotion_params["sigma0"] == SIGMA0


def test_big_endian_array_refused(saved):
    np.save(os.path.join(saved, "emotion.npy"), np.zeros((9, 3), dtype=">f4"))
    with pytest.raises(MapFormatError) as e:
        load_e2map(saved)
    assert "expected little-endian float32" in e.value.message


def test_inconsistent_map_is_not_saved(tmp_path):
    m = small_map()
    m.feature_cells = np.array([5, 0, 17, 26, 40], dtype=np.int32)
    d = str(tmp_path / "m")
    with pytest.raises(MapFormatError):
        save_e2map(m, d)
    assert not os.path.exists(os.path.join(d, "e2map.yaml"))


def test_save_over_existing_map_replaces_it(saved):
    m = load_e2map(saved, mmap=False)
    m.occupancy = m.occupancy.copy()
    m.occupancy[2, 2] = 100
    m.emotion = m.emotion_cells = None
    save_e2map(m, saved)
    r = load_e2map(saved)
    assert r.occupancy[2, 2] == 100
    assert 18 in r.emotion_cells.tolist()
