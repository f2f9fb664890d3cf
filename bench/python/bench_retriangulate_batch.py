# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Benchmark: the whole retriangulate_model (what `fisheyetri retriangulate` runs: its lifting, the
triangulateObservations solves, the bookkeeping) beside pycolmap's estimate_triangulation called once
per track on the same tracks, one thread, CPU time (time.process_time), in one process.

Per model and per round (--rounds, alternated so that the machine's load falls on every side alike):
the whole function, its solves alone (its triangulateObservations calls), optionally the function at
a reference git revision (--reference REV, e.g. main before a change: bench/python/retriangulate_same.py
loads it), and pycolmap's calls (ANGULAR_ERROR, max_error 2 degrees; the observations the
retriangulation solved: for an image repeated in a track the one it chose, as model_compare.py).
Prints each side's median and minimum over the rounds and the ratios of the medians.

    build/venv/bin/python bench/python/bench_retriangulate_batch.py /work/models/softmurata+BundleAdjustment \
        /work/models/upupupupupupupupup+splatam --rounds 7 --reference 80c368c
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from typing import Dict, List

import numpy as np

import bench_common
import fisheyetri as ft
from fisheyetri import colmap_model as cm
from fisheyetri import retriangulate as rt


def _timed_solves(log: List[float]):
    """ft.triangulateObservations wrapped: each call's CPU time goes to `log`."""
    real = ft.triangulateObservations

    def solve(*a, **k):
        c0 = time.process_time()
        r = real(*a, **k)
        log.append(time.process_time() - c0)
        return r

    return real, solve


def pycolmap_calls(model_dir: str, model, solved: np.ndarray, max_error_deg: float):
    """A function running estimate_triangulation once per track (the solved observations) and returning
    the CPU time of the calls alone."""
    import pycolmap

    _, cams_from_world, pc_cams, opts = bench_common.pycolmap_inputs(model_dir, model, max_error_deg)
    point_of = model.track_point_index()
    rows = np.flatnonzero(solved)
    starts = np.searchsorted(point_of[rows], np.arange(model.num_points + 1))
    xy = model.p2d_xy[model.track_flat][rows]  # COLMAP's own pixel convention
    img = model.track_image_index[rows]
    tracks = []
    for p in range(model.num_points):
        a, b = int(starts[p]), int(starts[p + 1])
        if b - a >= 2:
            ims = img[a:b].tolist()
            tracks.append((xy[a:b], [cams_from_world[i] for i in ims], [pc_cams[i] for i in ims]))

    def run() -> float:
        total = 0.0
        for pts, cw, cc in tracks:
            c0 = time.process_time()
            pycolmap.estimate_triangulation(pts, cw, cc, opts)
            total += time.process_time() - c0
        return total

    return run, len(tracks)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("models", nargs="+", help="COLMAP model folders")
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--reference", default=None, help="git revision of a retriangulate.py to time beside (e.g. 80c368c)")
    ap.add_argument("--max-angular-error", type=float, default=2.0, help="degrees")
    a = ap.parse_args()
    ref = None
    if a.reference:
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import retriangulate_same

        ref = retriangulate_same.load_reference(a.reference)
    ft.setNumThreads(1)
    method = int(ft.METHOD_AUTO)
    for d in a.models:
        model = cm.read_model(d)
        first = rt.retriangulate_model(model, method, a.max_angular_error)  # warm-up; its solved observations
        pc_run, tracks = pycolmap_calls(d, model, first.solved, a.max_angular_error)
        sides: Dict[str, List[float]] = {"whole": [], "solves": [], "pycolmap calls": []}
        if ref is not None:
            sides["reference whole"] = []
            sides["reference solves"] = []
            ref.retriangulate_model(model, method, a.max_angular_error)
        for _ in range(a.rounds):
            for name, fn in (("", rt.retriangulate_model), ("reference ", ref.retriangulate_model if ref else None)):
                if fn is None:
                    continue
                log: List[float] = []
                real, wrapped = _timed_solves(log)
                ft.triangulateObservations = wrapped
                try:
                    c0 = time.process_time()
                    fn(model, method, a.max_angular_error)
                    sides[name + "whole"].append(time.process_time() - c0)
                finally:
                    ft.triangulateObservations = real
                sides[name + "solves"].append(sum(log))
            sides["pycolmap calls"].append(pc_run())
        med = {k: statistics.median(v) for k, v in sides.items()}
        print(f"{os.path.basename(d.rstrip('/'))}: {model.num_points} points, {len(model.track_image)} observations, "
              f"{tracks} tracks for pycolmap; one thread, CPU s over {a.rounds} rounds (median, min)")
        for k, v in sides.items():
            print(f"  {k:<18} {med[k]:.4f}  {min(v):.4f}")
        pc = med["pycolmap calls"]
        line = (f"  ratios of medians: whole / pycolmap {med['whole'] / pc:.2f}, solves / pycolmap {med['solves'] / pc:.2f}, "
                f"bookkeeping (whole - solves) {med['whole'] - med['solves']:.4f} s")
        if ref is not None:
            line += (f"; reference whole / pycolmap {med['reference whole'] / pc:.2f}, "
                     f"whole / reference whole {med['whole'] / med['reference whole']:.2f}")
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
