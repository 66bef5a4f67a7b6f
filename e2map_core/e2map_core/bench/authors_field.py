#!/usr/bin/env python3
"""Baselines of the emotion field benchmark, both fed the Gaussians e2map_core computed
(sigma_x, sigma_y and weight of every occupied cell, read from a saved E2Map) so that they
compute the same field and can be checked against it:

- authors_field: the method of the E2Map authors' Python code (Kim et al. 2024): for each
  occupied cell, a scipy.stats.multivariate_normal evaluated on a square window around the
  cell whose half-size comes from the truncation threshold, values at or below the threshold
  dropped, weighted and added into the grid. One Python loop iteration per Gaussian.
- numpy_field: the same windowed field vectorised in NumPy (every Gaussian of one shape in
  one array operation, accumulated with bincount), a stronger peer than the loop.

Everything is in cell units, as in the authors' code and in e2map_core: means at cell
indices, sigma in cells, pdf and threshold per cell^2. (N_val, the count behind the initial
weights, is not recomputed here: the weights are e2map_core's.)

usage: authors_field.py <bench dir>   -> one JSON object on stdout (timings and check)
"""

import json
import math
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


def load_gaussians(map_dir):
    """(cells, params float64 [N, 3] = sigma_x m, sigma_y m, w, width, height, resolution, threshold)."""
    h = read_header(os.path.join(map_dir, "e2map.yaml"))
    cells = np.load(os.path.join(map_dir, "emotion_cells.npy")).astype(np.int64)
    params = np.load(os.path.join(map_dir, "emotion.npy")).astype(np.float64)
    return cells, params, int(h["width"]), int(h["height"]), float(h["resolution"]), float(h["threshold"])


def window_gap(sx, sy, threshold):
    """Half-size (cells) of the square window outside which the pdf is below the threshold:
    along the wider axis pdf(d) = peak * exp(-d^2 / (2 s^2)) meets the threshold at
    d = s * sqrt(2 ln(peak / threshold)); 0 when the peak itself is at or below it."""
    peak = 1.0 / (2.0 * math.pi * sx * sy)
    if peak <= threshold:
        return 0
    return int(math.floor(max(sx, sy) * math.sqrt(2.0 * math.log(peak / threshold)))) + 1


def authors_field(cells, params, width, height, resolution, threshold):
    """The field as the authors' code computes it: one scipy multivariate normal per Gaussian,
    evaluated on the meshgrid of its truncation window (clipped to the grid)."""
    field = np.zeros((height, width))
    for cell, (sxm, sym, w) in zip(cells, params):
        cx, cy = int(cell % width), int(cell // width)
        sx, sy = sxm / resolution, sym / resolution
        gap = window_gap(sx, sy, threshold)
        x0, x1 = max(cx - gap, 0), min(cx + gap + 1, width)
        y0, y1 = max(cy - gap, 0), min(cy + gap + 1, height)
        xs, ys = np.meshgrid(np.arange(x0, x1), np.arange(y0, y1))
        points = np.stack([xs.ravel(), ys.ravel()], axis=1).astype(np.float64)
        pdf = multivariate_normal(mean=[cx, cy], cov=[[sx * sx, 0.0], [0.0, sy * sy]]).pdf(points)
        pdf = np.atleast_1d(pdf)
        pdf[pdf <= threshold] = 0.0
        field[y0:y1, x0:x1] += w * pdf.reshape(y1 - y0, x1 - x0)
    return field


def numpy_field(cells, params, width, height, resolution, threshold):
    """The same windowed field, vectorised: Gaussians grouped by shape, each group's windows
    evaluated in one array expression and accumulated with one bincount."""
    shapes, inverse = np.unique(params[:, :2], axis=0, return_inverse=True)
    inverse = inverse.ravel()
    total = np.zeros(width * height)
    for s, (sxm, sym) in enumerate(shapes):
        members = np.nonzero(inverse == s)[0]
        sx, sy = sxm / resolution, sym / resolution
        gap = window_gap(sx, sy, threshold)
        d = np.arange(-gap, gap + 1)
        peak = 1.0 / (2.0 * np.pi * sx * sy)
        pdf = peak * np.exp(-0.5 * ((d[None, :] / sx) ** 2 + (d[:, None] / sy) ** 2))  # [dy, dx]
        pdf[pdf <= threshold] = 0.0
        cx = (cells[members] % width)[:, None, None] + d[None, None, :]
        cy = (cells[members] // width)[:, None, None] + d[None, :, None]
        inside = (cx >= 0) & (cx < width) & (cy >= 0) & (cy < height)
        values = params[members, 2][:, None, None] * pdf[None, :, :]
        values = np.broadcast_to(values, inside.shape)
        total += np.bincount((cy * width + cx)[inside], weights=values[inside], minlength=width * height)
    return total.reshape(height, width)


def max_rel_err(field, ours):
    """max |field - ours| / max |ours| (0 for two all-zero fields)."""
    scale = float(np.max(np.abs(ours)))
    diff = float(np.max(np.abs(field - ours)))
    return diff / scale if scale > 0.0 else diff


def check(map_dir, field_path):
    """Both baselines' max relative error against e2map_core's field saved at field_path."""
    cells, params, width, height, res, thr = load_gaussians(map_dir)
    ours = np.load(field_path).astype(np.float64)
    return {
        "authors": max_rel_err(authors_field(cells, params, width, height, res, thr), ours),
        "numpy": max_rel_err(numpy_field(cells, params, width, height, res, thr), ours),
    }


def timed(fn, args, runs, warmup=0):
    """(median ms, min ms over runs, last result), after `warmup` untimed runs."""
    for _ in range(warmup):
        fn(*args)
    times, out = [], None
    for _ in range(runs):
        t0 = time.perf_counter()
        out = fn(*args)
        times.append((time.perf_counter() - t0) * 1000.0)
    return float(np.median(times)), float(np.min(times)), out


def main():
    d = sys.argv[1]
    args = load_gaussians(os.path.join(d, "map_plain"))
    ours = np.load(os.path.join(d, "field_full.npy")).astype(np.float64)
    authors_ms, _, authors = timed(authors_field, args, 3)
    # As e2map_bench_core's emotion_full_ms: one warm-up, then 41 runs (median and min).
    numpy_ms, numpy_min_ms, vectorised = timed(numpy_field, args, 41, warmup=1)
    print(
        json.dumps(
            {
                "emotion_authors_gaussians": int(len(args[0])),
                "emotion_authors_ms": round(authors_ms, 3),
                "emotion_numpy_ms": round(numpy_ms, 3),
                "emotion_numpy_min_ms": round(numpy_min_ms, 3),
                "emotion_authors_check_max_rel_err": max_rel_err(authors, ours),
                "emotion_numpy_check_max_rel_err": max_rel_err(vectorised, ours),
            }
        )
    )


if __name__ == "__main__":
    main()
