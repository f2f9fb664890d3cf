# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Outlier views: fisheyetri's maximum consensus against pycolmap's LO-RANSAC (prints figures; not a test).

Protocol (issue 13): a rig of n cameras from ``makeSyntheticInstance`` (no calibration error);
P scene points from the same generator, projected into the rig with 1 px uniform noise per
coordinate; in every track k views (a seeded random choice) are moved by 40-300 px in a random
direction (redrawn until the pixel lifts). The true inlier set is the unmoved views.

Both methods get the same observations as bearings (the rays our cameras lift) and the same
angular threshold (``--threshold``, degrees, default 2, COLMAP's default):

* ``fisheyetri.triangulatePoints(..., maxAngularError=tau)``: one C++ call for the whole batch, one
  thread; also ``fisheyetri.triangulate`` called once per point from Python; both with the default
  inlier rule (the maximum consensus), with ``inlierRule=INLIERS_AT_POINT`` (the views within
  tau at the returned point, iterated from the maximum consensus; columns "at") and with
  ``INLIERS_AT_POINT_MSAC`` (that iteration restarted without each of its views, the fixed point
  of lowest sum_i min(theta_i^2, tau^2); columns "msac");
* ``pycolmap.estimate_triangulation`` with ``residual_type = ANGULAR_ERROR`` and
  ``ransac.max_error = tau``, once per point, each observation through a virtual camera whose
  optical axis is its bearing (as in bench_peers.py, so rays beyond the image plane keep their
  direction).

Reported per (n, k): the share of tracks whose inlier set equals the true one, the mean and
median 3-D error against the true point (over the tracks the method returns a point for), the
share returned, CPU microseconds per track, fisheyetri's time over pycolmap's (per call, both from
Python) and fisheyetri's consensusProven share. ``--losses N`` also prints, per cell, up to N tracks
where the at-point rule misses the true inlier set and pycolmap finds it (each view's angular
error at the true point, at fisheyetri's point and at pycolmap's).

    python bench/python/bench_consensus.py [--points 300] [--views 5 8 12] [--outliers 1 2 3 4] [--losses N]

Needs ``pip install pycolmap`` next to fisheyetri.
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
    raise SystemExit("bench_consensus.py needs pycolmap: pip install pycolmap") from exc


def per_track(body: Callable[[], object], count: int, min_seconds: float) -> float:
    """CPU seconds per track of body() (which handles `count` tracks), repeated for min_seconds."""
    calls = 0
    t0 = time.process_time()
    while True:
        body()
        calls += count
        elapsed = time.process_time() - t0
        if elapsed >= min_seconds:
            return elapsed / calls


def bearing_axis_rotations(bearings: np.ndarray) -> np.ndarray:
    """Rotations Q (..., 3, 3) with Q w = e_z for unit bearings w (..., 3)."""
    helper = np.where(np.abs(bearings[..., :1]) < 0.9, [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    a = np.cross(helper, bearings)
    a /= np.linalg.norm(a, axis=-1, keepdims=True)
    b = np.cross(bearings, a)
    return np.stack([a, b, bearings], axis=-2)


def make_tracks(n: int, k: int, points: int, seed: int):
    settings = dict(numCameras=n, imageNoise=1.0, calibrationError=0.0, maxRayAngleDeg=60.0, seed=seed)
    rig = ft.makeSyntheticInstance(index=0, **settings)
    cams = rig.cameras
    rng = np.random.default_rng(1000 * seed + 10 * n + k)
    truth, pixels, outlier = [], [], []
    index = 0
    while len(truth) < points:
        X = ft.makeSyntheticInstance(index=index, **settings).point
        index += 1
        uv = np.array([ft.projectPoints(X.reshape(1, 3), cam).reshape(2) for cam in cams])
        if not np.all(np.isfinite(uv)):
            continue
        uv += rng.uniform(-1.0, 1.0, uv.shape)
        bad = np.zeros(n, bool)
        bad[rng.choice(n, size=k, replace=False)] = True
        ok = True
        for v in np.flatnonzero(bad):
            for _ in range(50):
                r, a = rng.uniform(40.0, 300.0), rng.uniform(0.0, 2.0 * np.pi)
                moved = uv[v] + r * np.array([np.cos(a), np.sin(a)])
                if np.all(np.isfinite(ft.liftPoints(moved.reshape(1, 2), cams[v]))):
                    uv[v] = moved
                    break
            else:
                ok = False
        if ok:
            truth.append(X), pixels.append(uv), outlier.append(bad)
    return cams, np.array(truth), np.array(pixels), np.array(outlier)


def angular_errors(x: np.ndarray, centers: np.ndarray, bearings: np.ndarray) -> np.ndarray:
    """Each view's angle (degrees) between its world bearing and x - its centre."""
    d = x[None, :] - centers
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return np.rad2deg(np.arctan2(np.linalg.norm(np.cross(d, bearings), axis=1), np.sum(d * bearings, axis=1)))


def run(n: int, k: int, points: int, tau: float, min_seconds: float, seed: int, extra: dict, losses: int = 0) -> dict:
    cams, truth, pixels, outlier = make_tracks(n, k, points, seed)
    P = len(truth)
    cam_rays = np.stack([ft.liftPoints(pixels[:, v, :], cam).reshape(P, 3) for v, cam in enumerate(cams)], axis=1)
    axis_cams = bearing_axis_rotations(cam_rays)
    R_all = np.array([cam.R for cam in cams])
    t_all = np.array([cam.t.ravel() for cam in cams])
    rigids = [[pycolmap.Rigid3d(matrix=np.hstack([axis_cams[p, v] @ R_all[v], (axis_cams[p, v] @ t_all[v])[:, None]]))
               for v in range(n)] for p in range(P)]
    unit_pinhole = pycolmap.Camera(model="PINHOLE", width=2, height=2, params=[1.0, 1.0, 0.0, 0.0])
    pinholes = [unit_pinhole] * n
    axis_points = np.zeros((n, 2))
    options = pycolmap.EstimateTriangulationOptions()
    options.residual_type = pycolmap.TriangulationResidualType.ANGULAR_ERROR
    options.ransac.max_error = tau
    options.ransac.random_seed = 0
    options.min_tri_angle = 0.0

    ft.setNumThreads(1)
    params = ft.TriangulationParams(maxAngularError=tau, **extra)
    t_batch = per_track(lambda: ft.triangulatePoints(cams, pixels, params=params), P, min_seconds)
    batch = ft.triangulatePoints(cams, pixels, params=params)
    t_call = per_track(lambda: [ft.triangulate(cams, pixels[p], params=params) for p in range(P)], P, min_seconds)
    params_at = ft.TriangulationParams(maxAngularError=tau, inlierRule=ft.INLIERS_AT_POINT, **extra)
    t_batch_at = per_track(lambda: ft.triangulatePoints(cams, pixels, params=params_at), P, min_seconds)
    batch_at = ft.triangulatePoints(cams, pixels, params=params_at)
    t_call_at = per_track(lambda: [ft.triangulate(cams, pixels[p], params=params_at) for p in range(P)], P, min_seconds)
    params_ms = ft.TriangulationParams(maxAngularError=tau, inlierRule=ft.INLIERS_AT_POINT_MSAC, **extra)
    t_batch_ms = per_track(lambda: ft.triangulatePoints(cams, pixels, params=params_ms), P, min_seconds)
    batch_ms = ft.triangulatePoints(cams, pixels, params=params_ms)
    t_call_ms = per_track(lambda: [ft.triangulate(cams, pixels[p], params=params_ms) for p in range(P)], P, min_seconds)

    def colmap() -> tuple:
        xs = np.full((P, 3), np.nan)
        masks = np.zeros((P, n), bool)
        for p in range(P):
            r = pycolmap.estimate_triangulation(axis_points, rigids[p], pinholes, options)
            if r is not None:
                xs[p] = np.asarray(r["xyz"]).ravel()
                masks[p] = np.asarray(r["inliers"], bool)
        return xs, masks

    t_colmap = per_track(colmap, P, min_seconds)
    x_colmap, m_colmap = colmap()
    inliers_true = ~outlier

    def describe(x: np.ndarray, masks: np.ndarray, returned: np.ndarray) -> dict:
        err = np.linalg.norm(x[returned] - truth[returned], axis=1)
        return {
            "exact_inlier_sets": float(np.mean(np.all(masks == inliers_true, axis=1) & returned)),
            "mean_3d_error": float(err.mean()) if len(err) else float("nan"),
            "median_3d_error": float(np.median(err)) if len(err) else float("nan"),
            "returned": float(returned.mean()),
        }

    ft_returned = np.all(np.isfinite(batch.points), axis=1)
    out = {"n": n, "k": k, "tracks": P, "threshold_deg": float(np.rad2deg(tau))}
    out["fisheyetri"] = describe(batch.points, np.asarray(batch.inliers, bool), ft_returned)
    out["fisheyetri"].update(us_batch=1e6 * t_batch, us_per_call=1e6 * t_call,
                             consensus_proven=float(np.mean(batch.consensusProven)),
                             exact=float(np.mean(batch.exact)),
                             certified_by={int(c): int(m) for c, m in zip(*np.unique(batch.certifiedBy, return_counts=True))},
                             statuses={ft.statusToString(int(s)): int(c) for s, c in zip(*np.unique(batch.status, return_counts=True))})
    at_returned = np.all(np.isfinite(batch_at.points), axis=1)
    m_at = np.asarray(batch_at.inliers, bool)
    out["at_point"] = describe(batch_at.points, m_at, at_returned)
    out["at_point"].update(us_batch=1e6 * t_batch_at, us_per_call=1e6 * t_call_at,
                           consensus_proven=float(np.mean(batch_at.consensusProven)),
                           exact=float(np.mean(batch_at.exact)),
                           statuses={ft.statusToString(int(s)): int(c) for s, c in zip(*np.unique(batch_at.status, return_counts=True))})
    ms_returned = np.all(np.isfinite(batch_ms.points), axis=1)
    m_ms = np.asarray(batch_ms.inliers, bool)
    out["msac"] = describe(batch_ms.points, m_ms, ms_returned)
    out["msac"].update(us_batch=1e6 * t_batch_ms, us_per_call=1e6 * t_call_ms,
                       consensus_proven=float(np.mean(batch_ms.consensusProven)), exact=float(np.mean(batch_ms.exact)))
    out["pycolmap"] = describe(x_colmap, m_colmap, np.all(np.isfinite(x_colmap), axis=1))
    out["pycolmap"]["us_per_call"] = 1e6 * t_colmap
    out["time_ratio_call"] = t_call / t_colmap
    out["time_ratio_batch"] = t_batch / t_colmap
    out["time_ratio_call_at"] = t_call_at / t_colmap
    out["time_ratio_call_msac"] = t_call_ms / t_colmap
    # How the at-point sets that are not the true one differ from it (supersets hold an outlier,
    # subsets miss an inlier), against pycolmap's.
    def kinds(masks: np.ndarray, returned: np.ndarray) -> dict:
        wrong = returned & ~np.all(masks == inliers_true, axis=1)
        extra_views = np.any(masks & ~inliers_true, axis=1)
        missing = np.any(~masks & inliers_true, axis=1)
        return {"superset": int(np.sum(wrong & extra_views & ~missing)), "subset": int(np.sum(wrong & missing & ~extra_views)),
                "other": int(np.sum(wrong & extra_views & missing)), "none": int(np.sum(~returned))}
    out["at_point"]["wrong_sets"] = kinds(m_at, at_returned)
    out["msac"]["wrong_sets"] = kinds(m_ms, ms_returned)
    out["pycolmap"]["wrong_sets"] = kinds(m_colmap, np.all(np.isfinite(x_colmap), axis=1))
    if losses:
        centers = np.array([np.asarray(cam.center).ravel() for cam in cams])
        world = np.einsum("vji,pvj->pvi", R_all, cam_rays)  # R^T b: world bearings (P, V, 3)
        lost = np.flatnonzero(~np.all(m_at == inliers_true, axis=1) & np.all(m_colmap == inliers_true, axis=1))
        lost_ms = np.flatnonzero(~np.all(m_ms == inliers_true, axis=1) & np.all(m_colmap == inliers_true, axis=1))
        print(f"n = {n}, k = {k}: {len(lost)} tracks where at-point misses the true set and pycolmap finds it "
              f"({len(lost_ms)} for at-point-msac: {lost_ms.tolist()})")
        for p in lost[:losses]:
            fmt = lambda a: " ".join(f"{v:6.2f}" for v in a)  # noqa: E731
            print(f"  track {p}: outliers {np.flatnonzero(outlier[p]).tolist()}, at-point inliers "
                  f"{np.flatnonzero(m_at[p]).tolist()} (proven {bool(batch_at.consensusProven[p])}), max-consensus "
                  f"{np.flatnonzero(np.asarray(batch.inliers, bool)[p]).tolist()}")
            print(f"    theta (deg) at the true point: {fmt(angular_errors(truth[p], centers, world[p]))}")
            print(f"    theta at fisheyetri's (at)   : {fmt(angular_errors(batch_at.points[p], centers, world[p]))}"
                  f"   3-D error {np.linalg.norm(batch_at.points[p] - truth[p]):.3f}")
            print(f"    theta at pycolmap's          : {fmt(angular_errors(x_colmap[p], centers, world[p]))}"
                  f"   3-D error {np.linalg.norm(x_colmap[p] - truth[p]):.3f}")
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--points", type=int, default=300)
    ap.add_argument("--views", type=int, nargs="+", default=[5, 8, 12])
    ap.add_argument("--outliers", type=int, nargs="+", default=[1, 2, 3, 4])
    ap.add_argument("--threshold", type=float, default=2.0, help="degrees")
    ap.add_argument("--min-seconds", type=float, default=0.3)
    ap.add_argument("--seed", type=int, default=13)
    ap.add_argument("--proof-views", type=int, default=None, help="consensusMaxProofViews (default: the library's)")
    ap.add_argument("--json", help="also write the rows here")
    ap.add_argument("--losses", type=int, default=0, help="print up to this many tracks per cell that at-point loses")
    a = ap.parse_args()
    tau = np.deg2rad(a.threshold)
    extra = {} if a.proof_views is None else {"consensusMaxProofViews": a.proof_views}
    rows = [run(n, k, a.points, tau, a.min_seconds, a.seed, extra, a.losses)
            for n in a.views for k in a.outliers if k <= n - 3]
    print(f"pycolmap {pycolmap.__version__}, fisheyetri {ft.__version__}; threshold {a.threshold} deg; one thread; "
          "3-D errors over returned tracks (scene radius 100)")
    head = (f"{'n':>3} {'k':>2} | {'exact S ft':>10} {'at':>6} {'msac':>6} {'colmap':>7} | {'mean err ft':>11} {'at':>7} "
            f"{'msac':>7} {'colmap':>7} | {'median ft':>9} {'at':>7} {'msac':>7} {'colmap':>7} | {'ret ft':>6} {'colmap':>6} | "
            f"{'us ft batch':>11} {'ft call':>8} {'at call':>8} {'msac call':>9} {'colmap':>8} {'call/colmap':>11} "
            f"{'at/colmap':>9} {'msac/colmap':>11} | {'proven':>6} {'at':>6} {'msac':>6}")
    print(head)
    for r in rows:
        f, t, m, c = r["fisheyetri"], r["at_point"], r["msac"], r["pycolmap"]
        print(f"{r['n']:>3} {r['k']:>2} | {100 * f['exact_inlier_sets']:>9.1f}% {100 * t['exact_inlier_sets']:>5.1f}% "
              f"{100 * m['exact_inlier_sets']:>5.1f}% {100 * c['exact_inlier_sets']:>6.1f}% | {f['mean_3d_error']:>11.4f} "
              f"{t['mean_3d_error']:>7.4f} {m['mean_3d_error']:>7.4f} {c['mean_3d_error']:>7.4f} | "
              f"{f['median_3d_error']:>9.4f} {t['median_3d_error']:>7.4f} {m['median_3d_error']:>7.4f} "
              f"{c['median_3d_error']:>7.4f} | {100 * f['returned']:>5.1f}% {100 * c['returned']:>5.1f}% | "
              f"{f['us_batch']:>11.1f} {f['us_per_call']:>8.1f} {t['us_per_call']:>8.1f} {m['us_per_call']:>9.1f} "
              f"{c['us_per_call']:>8.1f} {r['time_ratio_call']:>11.2f} {r['time_ratio_call_at']:>9.2f} "
              f"{r['time_ratio_call_msac']:>11.2f} | {100 * f['consensus_proven']:>5.1f}% {100 * t['consensus_proven']:>5.1f}% "
              f"{100 * m['consensus_proven']:>5.1f}%  certifiedBy {f['certified_by']}")
    print("wrong inlier sets (superset / subset / other / no point): "
          + "; ".join(f"n{r['n']}k{r['k']} at {r['at_point']['wrong_sets']['superset']}/{r['at_point']['wrong_sets']['subset']}/"
                      f"{r['at_point']['wrong_sets']['other']}/{r['at_point']['wrong_sets']['none']} msac "
                      f"{r['msac']['wrong_sets']['superset']}/{r['msac']['wrong_sets']['subset']}/"
                      f"{r['msac']['wrong_sets']['other']}/{r['msac']['wrong_sets']['none']} colmap "
                      f"{r['pycolmap']['wrong_sets']['superset']}/{r['pycolmap']['wrong_sets']['subset']}/"
                      f"{r['pycolmap']['wrong_sets']['other']}/{r['pycolmap']['wrong_sets']['none']}" for r in rows))
    print(json.dumps({"bench": "bench_consensus", "pycolmap": pycolmap.__version__, "rows": rows}))
    if a.json:
        with open(a.json, "w", encoding="utf-8") as fh:
            json.dump({"bench": "bench_consensus", "pycolmap": pycolmap.__version__, "rows": rows}, fh, indent=1)


if __name__ == "__main__":
    main()
