# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Benchmark: the covariance's added cost on a real COLMAP model, through the Python API.

Every track of the model is re-triangulated by one ft.triangulateObservations call (METHOD_AUTO,
no outlier handling, one thread) with TriangulationParams.uncertainty = UNCERTAINTY_FAR_INTERVAL
(4, the default: no covariance), UNCERTAINTY_COVARIANCE | UNCERTAINTY_FAR_INTERVAL (5) and
UNCERTAINTY_COVARIANCE (1), the three calls interleaved, best of --repeats per setting. Printed:
CPU us per point of each and the added share over the default, on all tracks and per track-length
bin (2, 3-4, 5-9, 10+ views).

    nice build/venv/bin/python bench/python/bench_uncertainty_model.py /work/models/softmurata+BundleAdjustment
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import fisheyetri as ft
from fisheyetri import colmap_model as cm

MODES = ((4, "default (FAR_INTERVAL)"), (5, "COVARIANCE | FAR_INTERVAL"), (1, "COVARIANCE"))
BINS = ((2, 2), (3, 4), (5, 9), (10, 1 << 30))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("model")
    ap.add_argument("--repeats", type=int, default=7)
    a = ap.parse_args()
    ft.setNumThreads(1)
    model = cm.read_model(a.model)
    cameras = cm.cameras_for_images(model)
    point_of = model.track_point_index()
    image_of = model.track_image_index.astype(np.int32)
    uv = np.ascontiguousarray(model.p2d_xy[model.track_flat] - 0.5)
    # An image repeated in a track (the same point twice in one image): its first observation only
    # (triangulateObservations takes each (point, camera) pair once).
    key = point_of * max(model.num_images, 1) + image_of
    first = np.sort(np.unique(key, return_index=True)[1])
    dropped = len(point_of) - len(first)
    point_of, image_of, uv = point_of[first], np.ascontiguousarray(image_of[first]), np.ascontiguousarray(uv[first])
    lengths = np.bincount(point_of, minlength=model.num_points)
    print(f"{a.model}: {model.num_images} images, {model.num_points} points, {len(point_of)} observations, "
          f"{len(cameras)} cameras ({dropped} repeated-image observations dropped); one thread, METHOD_AUTO, best of {a.repeats}")
    sets = [("all tracks", np.ones(model.num_points, bool))]
    for lo, hi in BINS:
        sets.append((f"{lo}-{hi if hi < 1 << 29 else 'inf'} views", (lengths >= lo) & (lengths <= hi)))
    for name, keep in sets:
        rows = np.flatnonzero(keep[point_of])
        if not len(rows):
            continue
        # Renumber the kept points 0..P-1 (the call's point indices).
        kept = np.flatnonzero(keep)
        remap = np.full(model.num_points, -1, np.int64)
        remap[kept] = np.arange(len(kept))
        pi, ii, xy = remap[point_of[rows]], np.ascontiguousarray(image_of[rows]), np.ascontiguousarray(uv[rows])
        best = {m: np.inf for m, _ in MODES}
        covs = 0
        for _ in range(a.repeats):
            for m, _label in MODES:
                t0 = time.process_time()
                b = ft.triangulateObservations(cameras, pi, ii, xy, None, method=ft.METHOD_AUTO, uncertainty=m)
                best[m] = min(best[m], time.process_time() - t0)
                if m == 1:
                    covs = int(np.sum(np.isfinite(np.asarray(b.covariances).reshape(-1, 9)[:, 0])))
        base = best[4]
        P = len(kept)
        parts = [f"{name}: {P} points ({covs} with a covariance), default {1e6 * base / P:.2f} us/point"]
        for m, label in MODES[1:]:
            parts.append(f"{label} {1e6 * best[m] / P:.2f} us (+{100.0 * (best[m] - base) / base:.1f}%)")
        print("; ".join(parts))


if __name__ == "__main__":
    main()
