# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Benchmark: the repeated-image rules of retriangulate_model compared on real COLMAP models (fit, not time).

Per model, the retriangulation with repeated_images="best" (today's rule), "first", and the "best" of a
reference git revision (--reference REV: retriangulate.py at that revision, e.g. 5a5263c, main before
session 12, whose rule solved the first observation, then every point with a repeated image once more).
Printed per rule: points kept, certified share of the kept ones, the mean reprojection error of the
linked observations, the points solved twice, and against the reference: the sum over the points both
keep of the MSAC score sum_i min(theta_i^2, tau^2) over each point's solved observations at its point
(the quantity both rules minimize; lower is better), and the points where the rule scores lower / higher.

    build/venv/bin/python bench/python/bench_retriangulate_rules.py /work/models/softmurata+BundleAdjustment \
        /work/models/upupupupupupupupup+splatam --reference 5a5263c
"""

from __future__ import annotations

import argparse
import os
import sys

import numpy as np

import bench_common
import fisheyetri as ft
from fisheyetri import colmap_model as cm
from fisheyetri import retriangulate as rt


def scores(model, r, tau: float) -> np.ndarray:
    """(P,) the MSAC score of each kept point over its solved observations at its new XYZ (inf when dropped)."""
    cams = cm.cameras_for_images(model)
    point_of, image_of = model.track_point_index(), model.track_image_index
    el = np.flatnonzero(r.solved)
    b, _ = bench_common.camera_bearings(cams, image_of[el], model.p2d_xy[model.track_flat[el]] - 0.5)
    R = cm.quaternion_to_rotation(model.qvec)
    Xc = np.einsum("kij,kj->ki", R[image_of[el]], r.xyz[point_of[el]]) + model.tvec[image_of[el]]
    a = np.arctan2(np.linalg.norm(np.cross(b, Xc), axis=1), np.einsum("ki,ki->k", b, Xc))
    a2 = np.where(np.isfinite(a), np.minimum(a * a, tau * tau), tau * tau)
    s = np.bincount(point_of[el], weights=a2, minlength=model.num_points)
    keep = np.zeros(model.num_points, bool)
    keep[r.keep] = True
    return np.where(keep, s, np.inf)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("models", nargs="+", help="COLMAP model folders")
    ap.add_argument("--reference", default=None, help="git revision whose retriangulate.py is the reference")
    ap.add_argument("--max-angular-error", type=float, default=2.0, help="degrees")
    a = ap.parse_args()
    ref = None
    if a.reference:
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import retriangulate_same

        ref = retriangulate_same.load_reference(a.reference)
    ft.setNumThreads(1)
    method, tau = int(ft.METHOD_AUTO), np.radians(a.max_angular_error)
    for d in a.models:
        model = cm.read_model(d)
        runs = {"best": rt.retriangulate_model(model, method, a.max_angular_error),
                "first": rt.retriangulate_model(model, method, a.max_angular_error, repeated_images="first")}
        if ref is not None:
            runs[f"best at {a.reference}"] = ref.retriangulate_model(model, method, a.max_angular_error)
        base_name = f"best at {a.reference}" if ref is not None else "first"
        base = scores(model, runs[base_name], tau)
        print(f"{os.path.basename(d.rstrip('/'))}: {model.num_points} points, {len(model.track_image)} observations; "
              f"scores against {base_name}")
        for name, r in runs.items():
            s = scores(model, r, tau)
            both = np.isfinite(s) & np.isfinite(base)
            lower = int(np.sum(s[both] < base[both]))
            higher = int(np.sum(s[both] > base[both]))
            kept = len(r.keep)
            print(f"  {name:<16} kept {kept}, certified {100.0 * r.exact[r.keep].mean() if kept else 0:.3f}%, mean reprojection "
                  f"error {r.error_after:.5f} px, solved twice {r.repeated_resolved}; MSAC sum {s[both].sum():.6f} "
                  f"(reference {base[both].sum():.6f}), points lower {lower}, higher {higher}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
