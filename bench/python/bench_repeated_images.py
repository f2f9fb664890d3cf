# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Benchmark: what deciding a repeated image in a track costs and gains (retriangulate_model, one thread).

A COLMAP track can hold the same image twice; retriangulate_model solves the first observation of
each image, then tries the later one that fits best and keeps the lower MSAC score (see
python/fisheyetri/retriangulate.py). Synthetic mode: test/python/colmap_scene.py's model at
--points points, with the same image twice in --share of its outlier-free tracks of 4+ views (a copy
of one observation moved 8-40 px, placed before the good one with --order bad-first, after it with
good-first). In the same run, the model is re-triangulated with repeated_images="first" too (the
former rule, keep-first). Printed: pairs, decided, changed, points
solved twice, triangulation seconds (the repeated images are decided inside the one triangulateTracks
call since session 12: the step's cost is the time ratio against keep-first), the time ratio against
keep-first, and the median and mean 3-D error of the points with a pair against the truth, both ways.

    nice build/venv/bin/python bench/python/bench_repeated_images.py --points 20000 --order bad-first

--colmap-model DIR [DIR ...]: real models instead: tracks with a repeated image, pairs decided and
changed, and the time and mean reprojection error of the
kept observations against repeated_images="first".
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "test" / "python"))

import fisheyetri as ft  # noqa: E402
from fisheyetri import colmap_model as cm  # noqa: E402
from fisheyetri import retriangulate as rt  # noqa: E402

from colmap_scene import make_scene, with_repeated_images, write_text_model  # noqa: E402


def _errors(scene, book, m, r, rows_of_points):
    xyz = {int(m.point_ids[k]): r.xyz[k] for k in r.keep.tolist()}
    out = []
    for p in rows_of_points:
        x = xyz.get(int(book["point_id"][p]))
        out.append(np.linalg.norm(x - scene.points[p]) if x is not None else np.nan)
    return np.array(out)


def _line(name, m, r):
    pt = m.track_point_index()
    key = pt * max(m.num_images, 1) + m.track_image_index
    _, counts = np.unique(key, return_counts=True)
    tracks = len(np.unique(pt[np.isin(key, np.unique(key)[counts > 1])])) if len(key) else 0
    t = r.seconds_triangulate
    print(f"{name}: {m.num_points} points, {tracks} tracks with a repeated image, {r.duplicates} observations "
          f"unlinked as repeated; pairs decided {r.repeated_decided}, changed {r.repeated_changed}, points solved "
          f"twice {r.repeated_resolved}; triangulation {t:.3f} s (the repeated images decided inside it)")


def _both(m, method, a):
    """retriangulate_model with repeated_images best and first, alternated --repeat times; each result
    carries the least triangulation time of its runs (the machine is shared)."""
    runs = {"best": [], "first": []}
    for _ in range(a.repeat):
        for rule in runs:
            runs[rule].append(rt.retriangulate_model(m, method, a.max_angular_error, repeated_images=rule))
    out = []
    for rule, rs in runs.items():
        best = min(rs, key=lambda x: x.seconds_triangulate)
        out.append(best)
    return out[0], out[1]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--points", type=int, default=20000)
    ap.add_argument("--share", type=float, default=0.3)
    ap.add_argument("--order", choices=["bad-first", "good-first"], default="bad-first")
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--max-angular-error", type=float, default=2.0)
    ap.add_argument("--colmap-model", nargs="+", default=None, metavar="DIR")
    ap.add_argument("--repeat", type=int, default=3, help="runs of each rule, alternated; the least time is printed")
    a = ap.parse_args()
    ft.setNumThreads(1)
    method = int(ft.METHOD_AUTO)
    if a.colmap_model:
        for d in a.colmap_model:
            try:
                m = cm.read_model(d)
            except ft.io.InputError as e:
                print(f"{d}: skipped ({e})")
                continue
            r, fr = _both(m, method, a)
            _line(d, m, r)
            print(f"  against first: triangulation {fr.seconds_triangulate:.3f} s (best / first "
                  f"{r.seconds_triangulate / fr.seconds_triangulate:.2f}); mean reprojection error of the kept "
                  f"observations {fr.error_after:.4f} px (first) -> {r.error_after:.4f} px (best); linked "
                  f"{int(fr.linked.sum())} -> {int(r.linked.sum())}; kept points {len(fr.keep)} -> {len(r.keep)}")
        return 0
    scene = make_scene(num_points=a.points, seed=a.seed)
    dup, pairs = with_repeated_images(scene, bad_first=a.order == "bad-first", share=a.share)
    with tempfile.TemporaryDirectory() as tmp:  # the cameras are read from the folder
        book = write_text_model(dup, tmp + "/dup")
        m = cm.read_model(tmp + "/dup")
        r, fr = _both(m, method, a)
    _line(f"synthetic, {a.order}, {len(pairs)} pairs", m, r)
    print(f"keep-first (repeated_images='first', the same model): triangulation {fr.seconds_triangulate:.3f} s; "
          f"ratio best / first {r.seconds_triangulate / fr.seconds_triangulate:.3f}")
    pts = dup.obs_point[pairs[:, 0]]
    e, fe = _errors(dup, book, m, r, pts), _errors(dup, book, m, fr, pts)
    both = np.isfinite(e) & np.isfinite(fe)
    print(f"3-D error of the {int(both.sum())} points with a pair (kept both ways): median {np.median(e[both]):.4g} "
          f"decided vs {np.median(fe[both]):.4g} keep-first; mean {np.mean(e[both]):.4g} vs {np.mean(fe[both]):.4g}; "
          f"worst {np.max(e[both]):.4g} vs {np.max(fe[both]):.4g} (scene units, points 4-8 from the cameras)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
