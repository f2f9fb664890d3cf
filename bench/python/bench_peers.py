"""Peer anchors for METHOD_AUTO (prints figures; not a test).

The same tracks go through fisheyetri and through pycolmap's multi-view triangulation:

* ``fisheyetri.triangulatePoints`` (one C++ call for the whole batch, one thread), ALGEBRAIC and AUTO;
* ``fisheyetri.triangulate`` called once per point from Python, AUTO;
* ``pycolmap.triangulate_multi_view_point`` (COLMAP's linear multi-view DLT on bearings), once per point;
* ``pycolmap.estimate_triangulation`` (COLMAP's LO-RANSAC + refinement, angular residuals), once per point.

Protocol: a rig of n cameras from ``makeSyntheticInstance`` (eta_IN = 1 px, eta_CE = 0.5 %, the
calibrated cameras are the perturbed ones); P scene points from the same generator, projected into
the true cameras with 1 px Gaussian noise. Rays are limited to 60 degrees off axis so that
COLMAP's perspective camera (PINHOLE on the lifted bearings) sees every observation. pycolmap has
no unified (Mei) model, so it receives the bearings our calibrated cameras lift, which is the
input its multi-view routine is designed for.

Reported per n: microseconds per point (process CPU time), the ratios to fisheyetri's batch
AUTO, the mean 3-D error against the true point, the share of points where each method's f (the
papers' residual 1 - mean cosine) is not above fisheyetri AUTO's, and AUTO's certified share.

    python bench/python/bench_peers.py [--points 2000] [--views 2 4 8 16 64] [--json out.json]

Needs ``pip install pycolmap`` (the ``bench`` extra) next to fisheyetri.
"""

from __future__ import annotations

import argparse
import json
import time
from typing import Callable

import numpy as np

import fisheyetri as ft

try:
    import pycolmap
except ImportError as exc:  # pragma: no cover - a benchmark, not a test
    raise SystemExit("bench_peers.py needs pycolmap: pip install pycolmap (or '.[bench]')") from exc


def per_point(body: Callable[[], object], count: int, min_seconds: float) -> float:
    """CPU seconds per point of body() (which handles `count` points), repeated for min_seconds."""
    calls = 0
    t0 = time.process_time()
    while True:
        body()
        calls += count
        elapsed = time.process_time() - t0
        if elapsed >= min_seconds:
            return elapsed / calls


def residual_f(points: np.ndarray, centers: np.ndarray, bearings: np.ndarray) -> np.ndarray:
    """f(x) = (1/n) sum_i ||u_i(x) - w_i||^2 / 2 per point; points (P,3), bearings (P,n,3) world."""
    d = points[:, None, :] - centers[None, :, :]
    u = d / np.linalg.norm(d, axis=2, keepdims=True)
    return 0.5 * np.mean(np.sum((u - bearings) ** 2, axis=2), axis=1)


def run(n: int, points: int, min_seconds: float, seed: int) -> dict:
    settings = dict(numCameras=n, imageNoise=1.0, calibrationError=0.5, maxRayAngleDeg=60.0, seed=seed)
    rig = ft.makeSyntheticInstance(index=0, **settings)
    cams, true_cams = rig.cameras, rig.trueCameras
    rng = np.random.default_rng(seed)
    truth = np.array([ft.makeSyntheticInstance(index=k, **settings).point for k in range(points)])
    pixels = np.empty((points, n, 2))
    for v, cam in enumerate(true_cams):
        pixels[:, v, :] = ft.projectPoints(truth, cam).reshape(points, 2) + rng.normal(0.0, 1.0, (points, 2))
    keep = np.all(np.isfinite(pixels), axis=(1, 2))
    pixels, truth = pixels[keep], truth[keep]
    points = len(truth)

    # Bearings in each calibrated camera's frame, their world-frame version and the centres.
    cam_rays = np.stack([ft.liftPoints(pixels[:, v, :], cam).reshape(points, 3) for v, cam in enumerate(cams)], axis=1)
    world_rays = np.einsum("vji,pvj->pvi", np.array([cam.R for cam in cams]), cam_rays)
    centers = np.array([cam.center.ravel() for cam in cams])
    cams_from_world = [np.hstack([cam.R, cam.t.reshape(3, 1)]) for cam in cams]
    rigids = [pycolmap.Rigid3d(matrix=m) for m in cams_from_world]
    f_px = float(cams[0].K[0, 0])
    pinholes = [pycolmap.Camera(model="PINHOLE", width=100000, height=100000, params=[f_px, f_px, 0.0, 0.0])
                for _ in cams]
    pin_points = f_px * cam_rays[:, :, :2] / cam_rays[:, :, 2:3]
    options = pycolmap.EstimateTriangulationOptions()
    options.ransac.random_seed = 0
    options.ransac.max_error = np.deg2rad(5.0)

    ft.setNumThreads(1)
    out: dict = {"n": n, "points": points}
    t_alg = per_point(lambda: ft.triangulatePoints(cams, pixels, method=ft.METHOD_ALGEBRAIC), points, min_seconds)
    t_auto = per_point(lambda: ft.triangulatePoints(cams, pixels, method=ft.METHOD_AUTO), points, min_seconds)
    batch = ft.triangulatePoints(cams, pixels, method=ft.METHOD_AUTO)

    few = min(points, 500)
    t_auto_call = per_point(lambda: [ft.triangulate(cams, pixels[k]) for k in range(few)], few, min_seconds)

    def colmap_dlt() -> np.ndarray:
        res = np.full((points, 3), np.nan)
        for k in range(points):
            x = pycolmap.triangulate_multi_view_point(cams_from_world, cam_rays[k])
            if x is not None:
                res[k] = np.asarray(x).ravel()
        return res

    def colmap_ransac(count: int) -> np.ndarray:
        res = np.full((count, 3), np.nan)
        for k in range(count):
            r = pycolmap.estimate_triangulation(pin_points[k], rigids, pinholes, options)
            if r is not None:
                res[k] = np.asarray(r["xyz"]).ravel()
        return res

    t_dlt = per_point(colmap_dlt, points, min_seconds)
    t_ransac = per_point(lambda: colmap_ransac(few), few, min_seconds)
    x_dlt, x_ransac = colmap_dlt(), colmap_ransac(points)

    f_auto = residual_f(batch.points, centers, world_rays)
    scale = np.linalg.norm(truth, axis=1).mean()

    def describe(name: str, x: np.ndarray, seconds: float) -> None:
        ok = np.all(np.isfinite(x), axis=1)
        f = residual_f(np.where(ok[:, None], x, 0.0), centers, world_rays)
        out[name] = {
            "us_per_point": 1e6 * seconds,
            "ratio_to_auto_batch": seconds / t_auto,
            "returned": float(ok.mean()),
            "mean_3d_error": float(np.linalg.norm(x[ok] - truth[ok], axis=1).mean()),
            "share_f_not_above_auto": float(np.mean(f[ok] <= f_auto[ok] * (1 + 1e-9) + 1e-15)),
        }

    describe("fisheyetri_algebraic_batch", ft.triangulatePoints(cams, pixels, method=ft.METHOD_ALGEBRAIC).points, t_alg)
    describe("fisheyetri_auto_batch", batch.points, t_auto)
    describe("fisheyetri_auto_per_call", batch.points, t_auto_call)
    describe("pycolmap_triangulate_multi_view_point", x_dlt, t_dlt)
    describe("pycolmap_estimate_triangulation", x_ransac, t_ransac)
    out["auto_certified_share"] = float(np.mean(batch.exact))
    out["scene_scale"] = float(scale)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--points", type=int, default=2000)
    ap.add_argument("--views", type=int, nargs="+", default=[2, 4, 8, 16, 64])
    ap.add_argument("--min-seconds", type=float, default=0.3)
    ap.add_argument("--seed", type=int, default=99)
    ap.add_argument("--json", help="also write the rows here")
    a = ap.parse_args()
    rows = [run(n, a.points, a.min_seconds, a.seed) for n in a.views]
    names = ["fisheyetri_algebraic_batch", "fisheyetri_auto_batch", "fisheyetri_auto_per_call",
             "pycolmap_triangulate_multi_view_point", "pycolmap_estimate_triangulation"]
    short = ["ft ALG batch", "ft AUTO batch", "ft AUTO call", "colmap DLT", "colmap RANSAC"]
    print(f"pycolmap {pycolmap.__version__}; fisheyetri AUTO certified share per n: "
          + ", ".join(f"n={r['n']}: {100 * r['auto_certified_share']:.2f}%" for r in rows))
    print(f"{'n':>3} | {'method':<14} {'us/point':>10} {'x AUTO batch':>13} {'3-D error':>10} {'f <= AUTO':>10} {'returned':>9}")
    for r in rows:
        for name, label in zip(names, short):
            m = r[name]
            print(f"{r['n']:>3} | {label:<14} {m['us_per_point']:>10.2f} {m['ratio_to_auto_batch']:>13.2f} "
                  f"{m['mean_3d_error']:>10.4f} {100 * m['share_f_not_above_auto']:>9.2f}% {100 * m['returned']:>8.2f}%")
    print(json.dumps({"bench": "bench_peers", "pycolmap": pycolmap.__version__, "rows": rows}))
    if a.json:
        with open(a.json, "w", encoding="utf-8") as fh:
            json.dump({"bench": "bench_peers", "pycolmap": pycolmap.__version__, "rows": rows}, fh, indent=1)


if __name__ == "__main__":
    main()
