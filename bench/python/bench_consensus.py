# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Outlier views: fisheyetri's inlier rules against pycolmap's LO-RANSAC (prints figures; not a test).

Protocol (issue 13): a rig of n cameras from ``makeSyntheticInstance`` (no calibration error);
P scene points from the same generator, projected into the rig with 1 px uniform noise per
coordinate; in every track k views (a seeded random choice) are moved by r px in a random
direction, r uniform in ``--outlier-px LO HI`` (default 40-300 px: gross outliers; 8-30 px gives
near-threshold ones, whose cone may still meet the inliers' within the threshold), redrawn until
the pixel lifts. The true inlier set is the unmoved views. ``--seeds`` draws one protocol per seed
(the rig and the tracks); the inlier rules were designed on seed 13, so 14 and 15 are held out.

Both methods get the same observations as bearings (the rays our cameras lift) and the same
angular threshold (``--threshold``, degrees, default 2, COLMAP's default):

* ``fisheyetri.triangulatePoints(..., maxAngularError=tau)``: one C++ call for the whole batch, one
  thread; also ``fisheyetri.triangulate`` called once per point from Python (like pycolmap), for
  each rule of ``--rules``: ``default`` (no inlierRule given: the library's default,
  INLIERS_AT_POINT_MSAC), ``max`` (INLIERS_MAX_CONSENSUS, the proof-first rule), ``at``
  (INLIERS_AT_POINT);
* ``pycolmap.estimate_triangulation`` with ``residual_type = ANGULAR_ERROR`` and
  ``ransac.max_error = tau``, once per point, each observation through a virtual camera whose
  optical axis is its bearing (as in bench_peers.py, so rays beyond the image plane keep their
  direction).

Reported per (seed, outlier range, n, k) and rule: the count of tracks whose inlier set equals the
true one, paired with pycolmap's on the same tracks (``+a/-b``: a tracks where ours is the true set
and pycolmap's is not, b the reverse), the mean and worst 3-D error against the true point (over
the tracks the method returns a point for), CPU microseconds per track (per call from Python for
both, and fisheyetri's batch), fisheyetri's time over pycolmap's per call, and the shares of
consensusProven and of certified (exact) points. ``--losses N`` also prints, per cell and rule, up
to N tracks that the rule misses and pycolmap finds (each view's angular error at the true point,
at fisheyetri's point and at pycolmap's).

    python bench/python/bench_consensus.py [--points 1000] [--seeds 14 15] [--outlier-px 40 300]
        [--views 5 8 12] [--outliers 1 2 3 4 5] [--rules default max] [--losses N] [--json FILE]

Needs ``pip install pycolmap`` next to fisheyetri.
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
    raise SystemExit("bench_consensus.py needs pycolmap: pip install pycolmap") from exc


def make_tracks(n: int, k: int, points: int, seed: int, outlier_px: tuple = (40.0, 300.0)):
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
                r, a = rng.uniform(*outlier_px), rng.uniform(0.0, 2.0 * np.pi)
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


RULES = {"default": None, "max": "INLIERS_MAX_CONSENSUS", "at": "INLIERS_AT_POINT", "msac": "INLIERS_AT_POINT_MSAC"}


def run(n: int, k: int, points: int, tau: float, min_seconds: float, seed: int, extra: dict, rules: list,
        outlier_px: tuple = (40.0, 300.0), losses: int = 0) -> dict:
    cams, truth, pixels, outlier = make_tracks(n, k, points, seed, outlier_px)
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

    def colmap() -> tuple:
        xs = np.full((P, 3), np.nan)
        masks = np.zeros((P, n), bool)
        for p in range(P):
            r = pycolmap.estimate_triangulation(axis_points, rigids[p], pinholes, options)
            if r is not None:
                xs[p] = np.asarray(r["xyz"]).ravel()
                masks[p] = np.asarray(r["inliers"], bool)
        return xs, masks

    t_colmap = cpu_seconds_per_item(colmap, P, min_seconds)
    x_colmap, m_colmap = colmap()
    inliers_true = ~outlier
    c_returned = np.all(np.isfinite(x_colmap), axis=1)
    c_right = np.all(m_colmap == inliers_true, axis=1) & c_returned

    def describe(x: np.ndarray, masks: np.ndarray, returned: np.ndarray) -> dict:
        err = np.linalg.norm(x[returned] - truth[returned], axis=1)
        return {
            "true_sets": int(np.sum(np.all(masks == inliers_true, axis=1) & returned)),
            "mean_3d_error": float(err.mean()) if len(err) else float("nan"),
            "median_3d_error": float(np.median(err)) if len(err) else float("nan"),
            "max_3d_error": float(err.max()) if len(err) else float("nan"),
            "returned": int(returned.sum()),
        }

    out = {"seed": seed, "outlier_px": list(outlier_px), "n": n, "k": k, "tracks": P,
           "threshold_deg": float(np.rad2deg(tau))}
    out["pycolmap"] = describe(x_colmap, m_colmap, c_returned)
    out["pycolmap"]["us_per_call"] = 1e6 * t_colmap
    centers = np.array([np.asarray(cam.center).ravel() for cam in cams])
    world = np.einsum("vji,pvj->pvi", R_all, cam_rays)  # R^T b: world bearings (P, V, 3)
    masks_of = {}
    for rule in rules:
        kw = dict(maxAngularError=tau, **extra)
        if RULES[rule] is not None:
            kw["inlierRule"] = getattr(ft, RULES[rule])
        params = ft.TriangulationParams(**kw)
        t_batch = cpu_seconds_per_item(lambda: ft.triangulatePoints(cams, pixels, params=params), P, min_seconds)
        batch = ft.triangulatePoints(cams, pixels, params=params)
        t_call = cpu_seconds_per_item(lambda: [ft.triangulate(cams, pixels[p], params=params) for p in range(P)], P, min_seconds)
        returned = np.all(np.isfinite(batch.points), axis=1)
        masks = np.asarray(batch.inliers, bool)
        masks_of[rule] = masks
        right = np.all(masks == inliers_true, axis=1) & returned
        d = describe(batch.points, masks, returned)
        err = np.linalg.norm(batch.points - truth, axis=1)
        err_c = np.linalg.norm(x_colmap - truth, axis=1)
        both = returned & c_returned
        d.update(inlier_rule=int(params.inlierRule), right_colmap_wrong=int(np.sum(right & ~c_right)),
                 wrong_colmap_right=int(np.sum(~right & c_right)),
                 closer_than_colmap=int(np.sum(both & (err < err_c))), farther_than_colmap=int(np.sum(both & (err > err_c))),
                 us_batch=1e6 * t_batch, us_per_call=1e6 * t_call, ratio_call=t_call / t_colmap,
                 consensus_proven=float(np.mean(batch.consensusProven)), exact=float(np.mean(batch.exact)),
                 statuses={ft.statusToString(int(s)): int(c) for s, c in zip(*np.unique(batch.status, return_counts=True))})
        out[rule] = d
        if losses:
            lost = np.flatnonzero(~right & c_right)
            print(f"seed {seed}, {outlier_px[0]:g}-{outlier_px[1]:g} px, n = {n}, k = {k}, rule {rule}: "
                  f"{len(lost)} tracks missed where pycolmap finds the true set: {lost.tolist()}")
            fmt = lambda a: " ".join(f"{v:6.2f}" for v in a)  # noqa: E731
            for p in lost[:losses]:
                print(f"  track {p}: outliers {np.flatnonzero(outlier[p]).tolist()}, inliers "
                      f"{np.flatnonzero(masks[p]).tolist()} (proven {bool(batch.consensusProven[p])}, status "
                      f"{ft.statusToString(int(batch.status[p]))})")
                print(f"    theta (deg) at the true point: {fmt(angular_errors(truth[p], centers, world[p]))}")
                print(f"    theta at fisheyetri's        : {fmt(angular_errors(batch.points[p], centers, world[p]))}"
                      f"   3-D error {err[p]:.3f}")
                print(f"    theta at pycolmap's          : {fmt(angular_errors(x_colmap[p], centers, world[p]))}"
                      f"   3-D error {err_c[p]:.3f}")
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--points", type=int, default=1000)
    ap.add_argument("--views", type=int, nargs="+", default=[5, 8, 12])
    ap.add_argument("--outliers", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    ap.add_argument("--outlier-px", type=float, nargs=2, default=[40.0, 300.0], metavar=("LO", "HI"))
    ap.add_argument("--threshold", type=float, default=2.0, help="degrees")
    ap.add_argument("--min-seconds", type=float, default=0.3)
    ap.add_argument("--seeds", type=int, nargs="+", default=[14, 15], help="13 is the design seed; 14, 15 held out")
    ap.add_argument("--rules", nargs="+", choices=list(RULES), default=["default", "max"])
    ap.add_argument("--proof-views", type=int, default=None, help="consensusMaxProofViews (default: the library's)")
    ap.add_argument("--json", help="also write the rows here")
    ap.add_argument("--losses", type=int, default=0, help="print up to this many tracks per cell that a rule loses")
    a = ap.parse_args()
    tau = np.deg2rad(a.threshold)
    extra = {} if a.proof_views is None else {"consensusMaxProofViews": a.proof_views}
    px = tuple(a.outlier_px)
    rows = [run(n, k, a.points, tau, a.min_seconds, seed, extra, a.rules, px, a.losses)
            for seed in a.seeds for n in a.views for k in a.outliers if k <= n - 3]
    print(f"pycolmap {pycolmap.__version__}, fisheyetri {ft.__version__}; threshold {a.threshold} deg; outliers "
          f"{px[0]:g}-{px[1]:g} px; one thread; 3-D errors over returned tracks (scene radius 100); "
          "true sets: count of tracks; +a/-b: ours true & pycolmap not / the reverse")
    head = f"{'seed':>4} {'n':>3} {'k':>2} {'P':>5} | {'colmap':>6}"
    for rule in a.rules:
        head += f" | {rule + ' true':>12} {'+a/-b':>9}"
    head += f" | {'mean err colmap':>15}" + "".join(f" {rule:>8}" for rule in a.rules)
    head += f" | {'worst colmap':>12}" + "".join(f" {rule:>8}" for rule in a.rules)
    head += f" | {'us/call colmap':>14}" + "".join(f" {rule:>8} {'ratio':>5}" for rule in a.rules)
    head += " | " + " ".join(f"{rule + ' batch':>13}" for rule in a.rules)
    head += " | " + " ".join(f"{'proven ' + rule:>14} {'exact':>6}" for rule in a.rules)
    print(head)
    for r in rows:
        c = r["pycolmap"]
        line = f"{r['seed']:>4} {r['n']:>3} {r['k']:>2} {r['tracks']:>5} | {c['true_sets']:>6}"
        for rule in a.rules:
            f = r[rule]
            line += f" | {f['true_sets']:>12} {'+' + str(f['right_colmap_wrong']) + '/-' + str(f['wrong_colmap_right']):>9}"
        line += f" | {c['mean_3d_error']:>15.4f}" + "".join(f" {r[rule]['mean_3d_error']:>8.4f}" for rule in a.rules)
        line += f" | {c['max_3d_error']:>12.3f}" + "".join(f" {r[rule]['max_3d_error']:>8.3f}" for rule in a.rules)
        line += f" | {c['us_per_call']:>14.1f}" + "".join(
            f" {r[rule]['us_per_call']:>8.1f} {r[rule]['ratio_call']:>5.2f}" for rule in a.rules)
        line += " | " + " ".join(f"{r[rule]['us_batch']:>13.1f}" for rule in a.rules)
        line += " | " + " ".join(f"{100 * r[rule]['consensus_proven']:>13.1f}% {100 * r[rule]['exact']:>5.1f}%"
                                 for rule in a.rules)
        print(line)
    tot = "all cells:"
    for rule in a.rules:
        tot += (f" {rule} {sum(r[rule]['true_sets'] for r in rows)} true sets (+{sum(r[rule]['right_colmap_wrong'] for r in rows)}"
                f"/-{sum(r[rule]['wrong_colmap_right'] for r in rows)}), worst mean err "
                f"{max(r[rule]['mean_3d_error'] for r in rows):.4f};")
    tot += (f" pycolmap {sum(r['pycolmap']['true_sets'] for r in rows)} true sets, worst mean err "
            f"{max(r['pycolmap']['mean_3d_error'] for r in rows):.4f}; of {sum(r['tracks'] for r in rows)} tracks")
    print(tot)
    print(json.dumps({"bench": "bench_consensus", "pycolmap": pycolmap.__version__, "rows": rows}))
    if a.json:
        with open(a.json, "w", encoding="utf-8") as fh:
            json.dump({"bench": "bench_consensus", "pycolmap": pycolmap.__version__, "rows": rows}, fh, indent=1)


if __name__ == "__main__":
    main()
