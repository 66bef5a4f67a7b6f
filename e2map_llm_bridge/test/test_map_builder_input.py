"""The map builder's settings and frame checks: every bad input is a clear error, before
anything reaches the C++ core (which checks again)."""

import math

import numpy as np
import pytest

from e2map_llm_bridge.errors import ConfigError
from e2map_llm_bridge.map_builder import Frame, FrameError, check_frame, load_mapping_settings


def _frame(**kw):
    base = dict(stamp=0.0, depth=np.ones((4, 6), np.float32), K=(5.0, 5.0, 3.0, 2.0), pose=np.eye(4))
    base.update(kw)
    return Frame(**base)


def test_shipped_settings_load_and_match_the_sample_room(tmp_path):
    s = load_mapping_settings("config/mapping.yaml")
    assert (s.width, s.height, s.encoder) == (160, 160, "labels")
    s2 = load_mapping_settings("config/mapping.yaml", {"resolution": 0.1})
    assert (s2.width, s2.height) == (80, 80)


@pytest.mark.parametrize(
    "overrides, message",
    [
        ({"resoluton": 0.05}, "unknown mapping settings: resoluton"),
        ({"resolution": 0.0}, "resolution must be a finite number > 0"),
        ({"voxel_size": float("nan")}, "voxel_size must be a finite number"),
        ({"carve_free_space": "yes"}, "carve_free_space must be true or false"),
        ({"insertion": "fast"}, "insertion must be one of scan_keys"),
        ({"size": [8.0]}, "size must be two finite numbers"),
        ({"size": [8.0, -1.0]}, "size must be > 0"),
    ],
)
def test_bad_settings_name_the_key(overrides, message):
    with pytest.raises(ConfigError, match=message):
        load_mapping_settings("", overrides)


def test_missing_or_broken_settings_file(tmp_path):
    with pytest.raises(ConfigError, match="not found"):
        load_mapping_settings(str(tmp_path / "none.yaml"))
    bad = tmp_path / "bad.yaml"
    bad.write_text("mapping: [unclosed\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_mapping_settings(str(bad))


def test_good_frame_passes():
    check_frame(_frame(segmentation=np.zeros((4, 6), np.uint16), rgb=np.zeros((4, 6, 3), np.uint8)))


@pytest.mark.parametrize(
    "kw, message",
    [
        ({"depth": np.ones((4, 6), np.float64)}, "depth must be float32"),
        ({"depth": np.ones((4, 6, 1), np.float32)}, "depth must be float32"),
        ({"K": (5.0, float("nan"), 3.0, 2.0)}, "intrinsics"),
        ({"K": (5.0, 5.0, 3.0)}, "intrinsics"),
        ({"pose": np.full((4, 4), math.nan)}, "finite 4x4"),
        ({"pose": np.diag([2.0, 1.0, 1.0, 1.0])}, "not a rotation"),
        ({"pose": np.diag([-1.0, 1.0, 1.0, 1.0])}, "not a rotation"),
        ({"segmentation": np.zeros((3, 6), np.uint16)}, "segmentation image is"),
        ({"rgb": np.zeros((4, 5, 3), np.uint8)}, "rgb image is"),
    ],
)
def test_bad_frames_are_refused_with_the_reason(kw, message):
    with pytest.raises(FrameError, match=message):
        check_frame(_frame(**kw))
