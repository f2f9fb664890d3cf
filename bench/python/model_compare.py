# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""fisheyetri against pycolmap.estimate_triangulation on the tracks of one COLMAP model, one thread,
in one process (bench_forward.py's synthetic video, bench_retriangulate.py --colmap-model DIR).

Timed, all on the same tracks (the retriangulation's: for an image repeated in a track, the
observation it chose; observations that lift), CPU time (time.process_time):
- fisheyetri batch: retriangulate_model() (lifting, triangulateObservations, bookkeeping), with
  METHOD_AUTO and METHOD_ALGEBRAIC, maxAngularError 2 degrees;
- fisheyetri per call: ft.triangulate() once per track from Python (METHOD_AUTO), the per-point CPU
  time of each call (mean and worst per bin) and certifiedBy;
- pycolmap per call: estimate_triangulation once per track (ANGULAR_ERROR, max_error 2 degrees),
  the same way; and each tool's per-call overhead on a trivial two-view track.
Ratios are labelled "batch vs per call" where the two sides are timed differently.
"""

from __future__ import annotations

import math
import time
from typing import Any, Dict, List

import numpy as np

import bench_common
import fisheyetri as ft
from fisheyetri import colmap_model as cm
from fisheyetri import retriangulate as rt

BINS = [(2, 4), (5, 9), (10, 15), (16, 25), (26, 40), (41, 10 ** 9)]


def _tracks(model: Any, cameras: List[Any]) -> Dict[str, Any]:
    """The retriangulation's rows: first observation of each (point, image), lifting pixels."""
    point_of = model.track_point_index()
    image_of = model.track_image_index
    uv = model.p2d_xy[model.track_flat] - 0.5
    M = len(image_of)
    key = point_of * max(model.num_images, 1) + image_of
    order = np.argsort(key, kind="stable")
    dup = np.zeros(M, bool)
    dup[order[1:]] = key[order[1:]] == key[order[:-1]]
    _, lifts = bench_common.camera_bearings(cameras, image_of, uv)
    rows = np.flatnonzero(~dup & lifts)
    starts = np.searchsorted(point_of[rows], np.arange(model.num_points + 1))
    return {"rows": rows, "starts": starts, "point_of": point_of, "image_of": image_of, "uv": uv}


def _overhead(fn, repeats: int = 2000) -> float:
    c0 = time.process_time()
    for _ in range(repeats):
        fn()
    return (time.process_time() - c0) / repeats


def _pycolmap_calls(model_dir: str, model: Any, rows: np.ndarray, starts: np.ndarray, img_rows: np.ndarray,
                    max_error_deg: float) -> np.ndarray:
    """CPU time of each track's pycolmap.estimate_triangulation call (NaN for a track under two views)."""
    import pycolmap

    P = model.num_points
    pc_cpu = np.full(P, np.nan)
    _, cams_from_world, pc_cams, opts = bench_common.pycolmap_inputs(model_dir, model, max_error_deg)
    xy = model.p2d_xy[model.track_flat][rows]  # COLMAP's own pixel convention
    for p in range(P):
        a, b = int(starts[p]), int(starts[p + 1])
        if b - a < 2:
            continue
        ims = img_rows[a:b].tolist()
        pts, cw, cc = xy[a:b], [cams_from_world[i] for i in ims], [pc_cams[i] for i in ims]
        c0 = time.process_time()
        pycolmap.estimate_triangulation(pts, cw, cc, opts)
        pc_cpu[p] = time.process_time() - c0
    return pc_cpu


def compare(model_dir: str, max_error_deg: float = 2.0, skip_pycolmap: bool = False, per_call: bool = True,
            rounds: int = 1) -> Dict[str, Any]:
    """The figures of the module doc. With rounds > 1, the two batches and pycolmap's calls are timed
    again in rounds - 1 further alternated rounds (AUTO batch, ALGEBRAIC batch, pycolmap's calls, in
    that order each round), and fig["rounds"] holds every round's three CPU times."""
    import pycolmap

    model = cm.read_model(model_dir)
    cameras = cm.cameras_for_images(model)
    tr = _tracks(model, cameras)
    rows, starts, uv, image_of = tr["rows"], tr["starts"], tr["uv"], tr["image_of"]
    P = model.num_points
    length = np.diff(starts)
    previous = ft.getNumThreads()
    ft.setNumThreads(1)
    fig: Dict[str, Any] = {"model": model_dir, "points": int(P), "images": int(model.num_images),
                           "observations_used": int(len(rows)), "duplicates_dropped": int(len(image_of) - len(rows))}
    # ---- fisheyetri batch (the retriangulate command's solve)
    c0 = time.process_time()
    res = rt.retriangulate_model(model, int(ft.METHOD_AUTO), max_error_deg)
    fig["ft_auto_batch_cpu"] = time.process_time() - c0
    c0 = time.process_time()
    res_alg = rt.retriangulate_model(model, int(ft.METHOD_ALGEBRAIC), max_error_deg)
    fig["ft_algebraic_batch_cpu"] = time.process_time() - c0
    kept = np.zeros(P, bool)
    kept[res.keep] = True
    fig["ft_auto_kept"] = int(kept.sum())
    fig["ft_auto_kept_certified"] = float(np.mean(res.exact[kept])) if kept.any() else float("nan")
    fig["ft_algebraic_kept"] = int(len(res_alg.keep))
    ft.setNumThreads(previous)
    # The per-call tools see the observations the retriangulation solved: for a repeated image, the one
    # it chose (the first or a later one, retriangulate.py's module doc), not always the first.
    if res.solved is not None:
        rows = np.flatnonzero(res.solved)
        starts = np.searchsorted(tr["point_of"][rows], np.arange(P + 1))
        length = np.diff(starts)
        fig["observations_used"] = int(len(rows))
        fig["duplicates_dropped"] = int(len(image_of) - len(rows))
        fig["repeated_images_changed"] = int(res.repeated_changed)
    # ---- per call, per track
    uv_rows = np.ascontiguousarray(uv[rows])
    img_rows = image_of[rows]
    ft_cpu = np.full(P, np.nan)
    ft_by = np.zeros(P, np.int64)
    ft_exact = np.zeros(P, bool)
    ft_status = np.full(P, -1, np.int64)
    params = ft.TriangulationParams()
    params.method = ft.METHOD_AUTO
    params.maxAngularError = math.radians(max_error_deg)
    if per_call:
        for p in range(P):
            a, b = int(starts[p]), int(starts[p + 1])
            if b - a < 2:
                continue
            cams = [cameras[i] for i in img_rows[a:b].tolist()]
            px = uv_rows[a:b]
            c0 = time.process_time()
            r = ft.triangulate(cams, px, params=params)
            ft_cpu[p] = time.process_time() - c0
            ft_by[p], ft_exact[p], ft_status[p] = r.certifiedBy, r.exact, r.status
    pc_cpu = np.full(P, np.nan)
    if not skip_pycolmap:
        rb, cams_from_world, pc_cams, opts = bench_common.pycolmap_inputs(model_dir, model, max_error_deg)
        ids = model.image_ids.tolist()
        pc_cpu = _pycolmap_calls(model_dir, model, rows, starts, img_rows, max_error_deg)
        # per-call overhead: a noise-free two-view track of the first two images
        i0, i1 = 0, min(1, len(ids) - 1)
        X = np.asarray(rb.images[ids[i0]].projection_center()) + 10.0 * np.asarray(rb.images[ids[i0]].viewing_direction())
        pts2 = [np.asarray(pc_cams[i].img_from_cam(cams_from_world[i] * X)) for i in (i0, i1)]
        fig["pc_trivial_call_cpu"] = _overhead(lambda: pycolmap.estimate_triangulation(pts2, [cams_from_world[i0], cams_from_world[i1]],
                                                                                       [pc_cams[i0], pc_cams[i1]], opts))
        px2 = np.array(pts2) - 0.5
        fig["ft_trivial_call_cpu"] = _overhead(lambda: ft.triangulate([cameras[i0], cameras[i1]], px2, params=params))
    fig["bins"] = []
    for lo, hi in BINS:
        sel = (length >= lo) & (length <= hi)
        if not sel.any():
            continue
        solved = sel & np.isin(ft_status, [int(ft.STATUS_OK), int(ft.STATUS_NOT_CERTIFIED)])
        row = {"views": f"{lo}-{hi if hi < 10 ** 8 else ''}", "tracks": int(sel.sum()), "solved": int(solved.sum()),
               "certified": float(ft_exact[solved].mean()) if solved.any() else float("nan"),
               "by": [int(np.sum(solved & ft_exact & (ft_by == k))) for k in (1, 2, 3)],
               "not_certified": int(np.sum(sel & (ft_status == int(ft.STATUS_NOT_CERTIFIED))))}
        for name, cpu in (("ft", ft_cpu), ("pc", pc_cpu)):
            c = cpu[sel & np.isfinite(cpu)]
            row[name + "_mean_ms"] = 1e3 * float(c.mean()) if len(c) else float("nan")
            row[name + "_worst_ms"] = 1e3 * float(c.max()) if len(c) else float("nan")
            row[name + "_sum"] = float(c.sum())
        fig["bins"].append(row)
    fig["ft_auto_per_call_cpu"] = float(np.nansum(ft_cpu))
    fig["ft_worst_call_ms"] = 1e3 * float(np.nanmax(ft_cpu)) if per_call else float("nan")
    fig["pc_per_call_cpu"] = float(np.nansum(pc_cpu))
    fig["rounds"] = [{"auto": fig["ft_auto_batch_cpu"], "algebraic": fig["ft_algebraic_batch_cpu"], "pycolmap": fig["pc_per_call_cpu"]}]
    for _ in range(rounds - 1):
        ft.setNumThreads(1)
        c0 = time.process_time()
        rt.retriangulate_model(model, int(ft.METHOD_AUTO), max_error_deg)
        auto = time.process_time() - c0
        c0 = time.process_time()
        rt.retriangulate_model(model, int(ft.METHOD_ALGEBRAIC), max_error_deg)
        alg = time.process_time() - c0
        ft.setNumThreads(previous)
        pc = float("nan") if skip_pycolmap else float(np.nansum(_pycolmap_calls(model_dir, model, rows, starts, img_rows, max_error_deg)))
        fig["rounds"].append({"auto": auto, "algebraic": alg, "pycolmap": pc})
    return fig


def report_rounds(fig: Dict[str, Any]) -> None:
    """Each round's AUTO batch / pycolmap and AUTO / ALGEBRAIC ratios, their median and worst."""
    rs = fig.get("rounds", [])
    if len(rs) < 2:
        return
    vs_pc = [r["auto"] / r["pycolmap"] for r in rs if r["pycolmap"] > 0]
    vs_alg = [r["auto"] / r["algebraic"] for r in rs]
    print(f"{len(rs)} alternated rounds (AUTO batch, ALGEBRAIC batch, pycolmap calls): AUTO batch / pycolmap "
          + " ".join(f"{v:.2f}" for v in vs_pc)
          + f" (median {float(np.median(vs_pc)):.2f}, worst {max(vs_pc):.2f}); AUTO/ALGEBRAIC median {float(np.median(vs_alg)):.2f}, "
          f"worst {max(vs_alg):.2f}; CPU medians AUTO {float(np.median([r['auto'] for r in rs])):.3f} s, "
          f"ALGEBRAIC {float(np.median([r['algebraic'] for r in rs])):.3f} s, pycolmap {float(np.median([r['pycolmap'] for r in rs])):.3f} s")


def report(fig: Dict[str, Any]) -> None:
    print(f"model {fig['model']}: {fig['points']} points, {fig['images']} images, {fig['observations_used']} observations used "
          f"({fig['duplicates_dropped']} dropped: repeated image or no lift); one thread, CPU time")
    print(f"{'views':>7} {'tracks':>6} {'solved':>6} {'certif.':>8} {'by1':>5} {'by2':>4} {'bySDP':>5} {'notC':>5} | "
          f"{'AUTO/call mean':>14} {'worst':>8} | {'pycolmap mean':>13} {'worst':>8}")
    for r in fig["bins"]:
        print(f"{r['views']:>7} {r['tracks']:>6} {r['solved']:>6} {100 * r['certified']:>7.2f}% {r['by'][0]:>5} {r['by'][1]:>4} "
              f"{r['by'][2]:>5} {r['not_certified']:>5} | {r['ft_mean_ms']:>12.3f}ms {r['ft_worst_ms']:>6.2f}ms | "
              f"{r['pc_mean_ms']:>11.3f}ms {r['pc_worst_ms']:>6.2f}ms")
    pc = fig["pc_per_call_cpu"]
    print(f"fisheyetri batch (retriangulate_model, one thread): AUTO {fig['ft_auto_batch_cpu']:.3f} s, "
          f"ALGEBRAIC {fig['ft_algebraic_batch_cpu']:.3f} s (AUTO/ALGEBRAIC {fig['ft_auto_batch_cpu'] / fig['ft_algebraic_batch_cpu']:.2f}); "
          f"kept {fig['ft_auto_kept']} points, certified {100 * fig['ft_auto_kept_certified']:.2f}% of them")
    print(f"per call from Python: fisheyetri AUTO {fig['ft_auto_per_call_cpu']:.3f} s (worst call {fig['ft_worst_call_ms']:.2f} ms), "
          f"pycolmap {pc:.3f} s")
    if pc > 0:
        print(f"ratios: fisheyetri AUTO batch / pycolmap per call {fig['ft_auto_batch_cpu'] / pc:.2f} (batch vs per call); "
              f"fisheyetri per call / pycolmap per call {fig['ft_auto_per_call_cpu'] / pc:.2f} (per call vs per call)")
        print(f"per-call overhead on a trivial two-view track: fisheyetri {1e6 * fig['ft_trivial_call_cpu']:.1f} us, "
              f"pycolmap {1e6 * fig['pc_trivial_call_cpu']:.1f} us")
