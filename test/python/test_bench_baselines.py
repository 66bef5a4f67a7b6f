"""The emotion benchmark's baselines (e2map_core/e2map_core/bench/authors_field.py) compute
e2map_core's field: checked on the small map of `e2map_bench_core check` (thick box, widened,
anisotropic and reweighted Gaussians), without timings, so a baseline that drifts from our
field fails here rather than in a benchmark nobody reads."""

import importlib.util
import os
import subprocess

import numpy as np
import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
MODULE = os.path.join(ROOT, "e2map_core", "e2map_core", "bench", "authors_field.py")


def load_module():
    """authors_field.py as a module (it lives in a bench folder, not on the Python path)."""
    spec = importlib.util.spec_from_file_location("authors_field", MODULE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def bench_executable():
    """e2map_bench_core on the workspace (CMAKE_PREFIX_PATH, then this checkout's .devel)."""
    prefixes = [p for p in os.environ.get("CMAKE_PREFIX_PATH", "").split(":") if p]
    for prefix in prefixes + [os.path.join(ROOT, ".devel")]:
        exe = os.path.join(prefix, "lib", "e2map_core", "e2map_bench_core")
        if os.access(exe, os.X_OK):
            return exe
    pytest.fail("e2map_bench_core not built (make build)")


@pytest.fixture(scope="module")
def check_map(tmp_path_factory):
    """Directory with map_plain/ (our Gaussians) and field_full.npy (our field)."""
    d = tmp_path_factory.mktemp("bench_check")
    subprocess.run([bench_executable(), "check", str(d)], check=True)
    return d


def test_baselines_reproduce_our_field(check_map):
    errors = load_module().check(str(check_map / "map_plain"), str(check_map / "field_full.npy"))
    assert errors["authors"] < 1e-6
    assert errors["numpy"] < 1e-6


def test_check_map_has_several_gaussian_shapes_and_weights(check_map):
    af = load_module()
    _, params, *_ = af.load_gaussians(str(check_map / "map_plain"))
    assert len(np.unique(params[:, :2], axis=0)) >= 2
    assert len(np.unique(params[:, 2])) >= 3


def test_check_detects_a_drifted_weight(check_map):
    af = load_module()
    cells, params, width, height, res, thr = af.load_gaussians(str(check_map / "map_plain"))
    ours = np.load(str(check_map / "field_full.npy")).astype(np.float64)
    params[len(params) // 2, 2] *= 1.01
    assert af.max_rel_err(af.numpy_field(cells, params, width, height, res, thr), ours) > 1e-6
    assert af.max_rel_err(af.authors_field(cells, params, width, height, res, thr), ours) > 1e-6


def test_window_covers_the_truncated_support():
    af = load_module()
    sx, sy, thr = 2.83, 4.5, 1e-4
    gap = af.window_gap(sx, sy, thr)
    peak = 1.0 / (2.0 * np.pi * sx * sy)
    assert peak * np.exp(-0.5 * (gap / sy) ** 2) <= thr
    assert peak * np.exp(-0.5 * ((gap - 1) / sy) ** 2) > thr
    assert af.window_gap(0.1, 0.1, 100.0) == 0
