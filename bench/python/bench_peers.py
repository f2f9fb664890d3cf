# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Peer anchors for METHOD_AUTO (prints figures; not a test).

The same tracks go through fisheyetri and through pycolmap's multi-view triangulation:

* ``fisheyetri.triangulatePoints`` (one C++ call for the whole batch, one thread), ALGEBRAIC and AUTO;
* ``fisheyetri.triangulate`` called once per point from Python, AUTO;
* ``pycolmap.triangulate_multi_view_point`` (COLMAP's linear multi-view DLT on bearings), once per point;
* ``pycolmap.estimate_triangulation`` (COLMAP's LO-RANSAC + refinement, angular residuals), once per point.

Protocol: a rig of n cameras from ``makeSyntheticInstance`` (eta_IN = 1 px, eta_CE = 0.5 %, the
calibrated cameras are the perturbed ones, rays within 60 degrees of the axis for instance 0's
point); P scene points from the same generator, projected into the true cameras with 1 px
Gaussian noise. The 60-degree limit holds only for instance 0's own point: the other points land
up to 120 degrees off axis in rig 0 (the unified model with xi = 0.5 images them), and at n = 4
about 16 % of the views lie behind the image plane (the share is printed per n).

Every method receives the same observations as bearings, the rays our calibrated cameras lift:
``triangulate_multi_view_point`` takes bearings directly. ``estimate_triangulation`` takes pixels
and cameras, and a perspective camera cannot carry a ray behind its image plane (f xy / z would
flip it to the antipodal ray). So each of its observations gets its own virtual camera, the
calibrated camera rotated so that the bearing is its optical axis, with the pixel at the
principal point of a PINHOLE camera: the ray COLMAP recovers is the bearing, exactly, and its
cheirality test (positive depth in that frame) is ours, w_i.(x - c_i) > 0. (An earlier version
gave it f xy / z on the calibrated cameras, which biased its figures against it.)

Reported per n: microseconds per point (process CPU time), the ratios to fisheyetri's batch
AUTO, the mean 3-D error against the true point, the share of points where each method's f (the
papers' residual 1 - mean cosine) is not above fisheyetri AUTO's, and AUTO's certified share.

    python bench/python/bench_peers.py [--points 2000] [--views 2 4 8 16 64] [--json out.json]

Needs ``pip install pycolmap`` (the ``bench`` extra) next to fisheyetri.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

import fisheyetri as ft
from bench_common import bearing_axis_rotations, cpu_seconds_per_item

try:
    import pycolmap
except ImportError as exc:  # pragma: no cover - a benchmark, not a test
    raise SystemExit("bench_peers.py needs pycolmap: pip install pycolmap (or '.[bench]')") from exc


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
    behind_plane = cam_rays[:, :, 2] <= 0.0
    # estimate_triangulation: per observation, the calibrated camera turned so that its bearing is
    # the optical axis, observed at the principal point of a unit PINHOLE camera.
    axis_cams = bearing_axis_rotations(cam_rays)  # (P, n, 3, 3): Q w = e_z
    R_all = np.array([cam.R for cam in cams])
    t_all = np.array([cam.t.ravel() for cam in cams])
    rigids = [[pycolmap.Rigid3d(matrix=np.hstack([axis_cams[k, v] @ R_all[v], (axis_cams[k, v] @ t_all[v])[:, None]]))
               for v in range(n)] for k in range(points)]
    unit_pinhole = pycolmap.Camera(model="PINHOLE", width=2, height=2, params=[1.0, 1.0, 0.0, 0.0])
    pinholes = [unit_pinhole] * n
    axis_points = np.zeros((n, 2))
    options = pycolmap.EstimateTriangulationOptions()
    options.ransac.random_seed = 0
    options.ransac.max_error = np.deg2rad(5.0)

    ft.setNumThreads(1)
    out: dict = {"n": n, "points": points}
    t_alg = cpu_seconds_per_item(lambda: ft.triangulatePoints(cams, pixels, method=ft.METHOD_ALGEBRAIC), points, min_seconds)
    t_auto = cpu_seconds_per_item(lambda: ft.triangulatePoints(cams, pixels, method=ft.METHOD_AUTO), points, min_seconds)
    batch = ft.triangulatePoints(cams, pixels, method=ft.METHOD_AUTO)

    few = min(points, 500)
    t_auto_call = cpu_seconds_per_item(lambda: [ft.triangulate(cams, pixels[k]) for k in range(few)], few, min_seconds)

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
            r = pycolmap.estimate_triangulation(axis_points, rigids[k], pinholes, options)
            if r is not None:
                res[k] = np.asarray(r["xyz"]).ravel()
        return res

    t_dlt = cpu_seconds_per_item(colmap_dlt, points, min_seconds)
    t_ransac = cpu_seconds_per_item(lambda: colmap_ransac(few), few, min_seconds)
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
    out["share_views_behind_image_plane"] = float(behind_plane.mean())
    out["share_tracks_with_a_view_behind"] = float(np.any(behind_plane, axis=1).mean())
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
    print("views behind the image plane (every method gets them as bearings): "
          + ", ".join(f"n={r['n']}: {100 * r['share_views_behind_image_plane']:.1f}% of views, "
                      f"{100 * r['share_tracks_with_a_view_behind']:.1f}% of tracks" for r in rows))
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
