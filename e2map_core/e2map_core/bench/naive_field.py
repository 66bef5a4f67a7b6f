#!/usr/bin/env python3
"""Naive emotion field, computed the way the E2Map authors' Python code does it (Kim et al. 2024):
one scipy.stats.multivariate_normal per occupied cell, its pdf evaluated on every grid cell
(cell units), values at or below the threshold dropped, weighted and summed.

Evaluating all ~5000 Gaussians this way takes tens of seconds, so the script times a fixed
random subset of them (chosen by e2map_bench_core prepare, written to subset_cells.npy) and
scales the time linearly to all occupied cells. It also checks that the subset's field equals
the one e2map_core computed for the same Gaussians (field_subset.npy).

usage: naive_field.py <bench dir>   -> one JSON object on stdout
"""

import json
import os
import sys
import time

import numpy as np
from scipy.stats import multivariate_normal


def read_header(path):
    """The few e2map.yaml keys needed here (flat 'key: value' lines; no YAML library needed)."""
    out = {}
    with open(path) as fh:
        for line in fh:
            if ":" in line and not line.startswith("#"):
                key, _, value = line.strip().partition(":")
                out[key.strip()] = value.strip()
    return out


def naive_field(cells, params, width, height, resolution, threshold):
    ys, xs = np.mgrid[0:height, 0:width]
    points = np.stack([xs.ravel(), ys.ravel()], axis=1).astype(np.float64)  # (H*W, 2) cell coordinates
    field = np.zeros(width * height)
    for cell, (sx, sy, w) in zip(cells, params):
        mean = [cell % width, cell // width]
        cov = [[(sx / resolution) ** 2, 0.0], [0.0, (sy / resolution) ** 2]]
        pdf = multivariate_normal(mean=mean, cov=cov).pdf(points)
        pdf[pdf <= threshold] = 0.0
        field += w * pdf
    return field.reshape(height, width)


def main():
    d = sys.argv[1]
    h = read_header(os.path.join(d, "map_plain", "e2map.yaml"))
    width, height = int(h["width"]), int(h["height"])
    resolution, threshold = float(h["resolution"]), float(h["threshold"])
    all_cells = np.load(os.path.join(d, "map_plain", "emotion_cells.npy"), mmap_mode="r")
    all_params = np.load(os.path.join(d, "map_plain", "emotion.npy"), mmap_mode="r").astype(np.float64)
    subset = np.load(os.path.join(d, "subset_cells.npy"))
    pos = np.searchsorted(all_cells, subset)
    assert np.array_equal(all_cells[pos], subset)
    params = all_params[pos]
    times = []
    field = None
    for _ in range(3):
        t0 = time.perf_counter()
        field = naive_field(subset, params, width, height, resolution, threshold)
        times.append((time.perf_counter() - t0) * 1000.0)
    subset_ms = float(np.median(times))
    ours = np.load(os.path.join(d, "field_subset.npy"))
    err = float(np.max(np.abs(field - ours)) / np.max(np.abs(field)))
    full_est = subset_ms * len(all_cells) / len(subset)
    print(
        json.dumps(
            {
                "emotion_naive_subset_ms": round(subset_ms, 3),
                "emotion_naive_full_ms_est": round(full_est, 3),
                "emotion_naive_check_max_rel_err": err,
            }
        )
    )


if __name__ == "__main__":
    main()
