#!/usr/bin/env python3
# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""95% ellipsoids of a fisheye rig's points over their Monte Carlo clouds, and far points' intervals.

    python samples/python/plot_uncertainty.py [--out doc/images/uncertainty.png] [--draws 300] [--seed 1]

Four Kannala-Brandt (OPENCV_FISHEYE) cameras on a 1 m square look up; five points around them,
two of them below the cameras' horizon (rays past 90 degrees). Each point is triangulated from
--draws noisy pixel sets (1 px); the left panel shows the clouds (top view, deviations magnified
ten times) with the 95% ellipse of the covariance returned by the first noisy call (the
ellipsoid's outline in that view), the right
panel far points (two views, 0.5 to 5 degrees of parallax): the estimated distance of each draw
and its 95% distance interval (an arrow where it is open-ended). Prints the share of each cloud
inside its ellipsoid. Needs matplotlib (pip install '.[plots]').
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import fisheyetri as ft

ROOT = Path(__file__).resolve().parents[2]
CHI2_3_95 = 7.814727903251178
ZOOM = 10


def rotation(rvec):
    rvec = np.asarray(rvec, float)
    t = np.linalg.norm(rvec)
    if t == 0:
        return np.eye(3)
    k = rvec / t
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(t) * K + (1 - np.cos(t)) * K @ K


def camera(model, params, centre, rvec, size):
    R = rotation(rvec)
    t = -R @ np.asarray(centre, float)
    return ft.Camera(model=model, params=np.asarray(params, float), R=R, t=t, imageSize=size)


def project(cam, X):
    uv = ft.projectPoints(np.asarray([X], float), cam)
    return np.asarray(uv, float).reshape(-1, 2)[0]


def fisheye_rig():
    kb = [300, 300, 640, 640, 0.02, -0.005, 0.001, 0.0]
    h = 0.5
    return [camera(ft.MODEL_OPENCV_FISHEYE, kb, c, r, (1280, 1280))
            for c, r in [((-h, -h, 0), (0.02, 0.01, 0.3)), ((h, -h, 0), (-0.01, 0.03, 1.2)),
                         ((h, h, 0), (0.03, -0.02, 2.0)), ((-h, h, 0), (-0.02, -0.01, -0.7))]]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=str(ROOT / "build" / "figures" / "uncertainty.png"))
    ap.add_argument("--draws", type=int, default=300)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args(argv)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rng = np.random.default_rng(args.seed)
    cams = fisheye_rig()
    points = [np.array(p) for p in [(3.0, 0.8, -0.45), (-2.5, 1.5, -0.3), (1.5, -2.0, 2.0), (0.3, 0.4, 3.0), (-1.0, -1.8, 1.0)]]
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 5))
    for c in cams:
        ax.plot(*c.center[:2], "ks", ms=5)
    print("fisheye rig, %d draws per point, 1 px:" % args.draws)
    for X in points:
        exact = np.array([project(c, X) for c in cams])
        est, nees, cov = [], [], None
        for k in range(args.draws):
            r = ft.triangulate(cams, exact + rng.normal(0, 1, exact.shape))
            if r.status != ft.STATUS_OK:
                continue
            if cov is None:
                cov = r.covariance
            est.append(r.point)
            e = r.point - X
            nees.append(e @ np.linalg.solve(r.covariance, e))
        est = np.array(est)
        inside = np.mean(np.array(nees) <= CHI2_3_95)
        local = [np.asarray(c.R) @ (X - c.center) for c in cams]
        ray = max(np.degrees(np.arctan2(np.linalg.norm(v[:2]), v[2])) for v in local)
        print("  point (%5.2f, %5.2f, %5.2f): largest ray angle %5.1f deg, NEES mean %.2f, inside 95%%: %.1f%%"
              % (*X, ray, np.mean(nees), 100 * inside))
        shown = X + ZOOM * (est - X)  # deviations magnified ZOOM times
        ax.plot(shown[:, 0], shown[:, 1], ".", ms=1.5, alpha=0.5)
        # Outline in the top view of the 95% ellipsoid (x, y marginal of the 3-D region).
        C2 = cov[:2, :2]
        vals, vecs = np.linalg.eigh(C2)
        a = np.linspace(0, 2 * np.pi, 100)
        ring = vecs @ (np.sqrt(CHI2_3_95 * vals)[:, None] * np.array([np.cos(a), np.sin(a)]))
        ax.plot(X[0] + ZOOM * ring[0], X[1] + ZOOM * ring[1], "k-", lw=0.8)
    ax.set_aspect("equal")
    ax.set_title("KB4 fisheye rig: clouds, 95%% ellipsoids (top view, errors x%d)" % ZOOM)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")

    pin = [500, 500, 320, 240]
    two = [camera(ft.MODEL_PINHOLE, pin, (-0.5, 0, 0), (0, 0, 0), (640, 480)),
           camera(ft.MODEL_PINHOLE, pin, (0.5, 0, 0), (0, 0, 0), (640, 480))]
    params = ft.TriangulationParams()
    params.uncertainty = ft.UNCERTAINTY_ALL
    row = 0
    print("far points, two views, 1 px, 95% intervals:")
    for par in [5.0, 2.0, 1.0, 0.5]:
        depth = 1.0 / (2 * np.tan(np.radians(par) / 2))
        X = np.array([0.2, 0.1, depth])
        truth = np.linalg.norm(X)
        exact = np.array([project(c, X) for c in two])
        covered = opened = 0
        for k in range(12):
            r = ft.triangulate(two, exact + rng.normal(0, 1, exact.shape), params=params)
            lo, hi = r.distanceInterval
            if not np.isfinite(lo):
                continue
            covered += lo <= truth <= hi
            y = row
            row += 1
            top = hi if np.isfinite(hi) else 4 * truth
            bx.plot([lo / truth, top / truth], [y, y], "-", color="C0" if np.isfinite(hi) else "C3", lw=2)
            if not np.isfinite(hi):
                bx.annotate("", xy=(4.2, y), xytext=(4.0, y), arrowprops=dict(arrowstyle="->", color="C3"))
                opened += 1
            if r.status in (ft.STATUS_OK, ft.STATUS_NOT_CERTIFIED):
                bx.plot(np.linalg.norm(r.point - 0.5 * (two[0].center + two[1].center)) / truth, y, "k|")
        bx.text(4.3, row - 6, "%.1f deg" % par, va="center")
        print("  parallax %.1f deg (distance %.0f): %d of 12 intervals hold the truth, %d open-ended" % (par, truth, covered, opened))
        row += 3
    bx.axvline(1.0, color="k", lw=0.5)
    bx.set_xlim(0, 4.8)
    bx.set_yticks([])
    bx.set_xlabel("distance / true distance (interval; | the estimate)")
    bx.set_title("two views, 0.5-5 deg: 95% distance intervals (red: open)")
    fig.tight_layout()
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=90)
    print("wrote", out, "(%d KB)" % (out.stat().st_size // 1024))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
