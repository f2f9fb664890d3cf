# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Benchmark: `fisheyetri retriangulate` on a synthetic COLMAP model against
pycolmap.estimate_triangulation on the same tracks and cameras.

The scene is test/python/colmap_scene.py's at --points points: OPENCV_FISHEYE cameras (one of
220 degrees looking sideways, so that many observations lie beyond 90 degrees from its axis), OPENCV
and SIMPLE_RADIAL, 0.3 px noise, 4 % outlier observations. The model is written as text and turned
into COLMAP binary files by pycolmap; both tools then see the same binary model.

- fisheyetri: the whole command (read the binary model, re-triangulate with --max-angular-error 2,
  write the model and certificates.csv), with the time of each phase.
- pycolmap: estimate_triangulation per track (COLMAP's own lens models, ANGULAR_ERROR residual,
  max_error 2 degrees, COLMAP's LO-RANSAC), one Python call per track; the model's reading and the
  Python loop that builds the inputs are timed apart from the calls.

Printed: points recovered (of the points in the model), mean and median 3-D error to the truth,
the share of outlier observations rejected and of the observations beyond 90 degrees kept, and
times. ``--json FILE`` writes the figures too. ``--inlier-rule A [B ...]``: the rule of the run
(A, default at-point-msac, the library's default); each further rule is re-run on the same model
(retriangulate_model only) and printed beside it, e.g. ``--inlier-rule at-point-msac max-consensus``
for the new default against the former one in one run.

    nice build/venv/bin/python bench/python/bench_retriangulate.py --points 100000 --threads 2

With ``--colmap-model DIR`` it measures a real model instead (model_compare.py): on its tracks, one
thread, fisheyetri's batch (retriangulate_model) and per-call (ft.triangulate from Python) CPU time
beside pycolmap's per-call time, per track-length bin, with each tool's per-call overhead on a
trivial track; every ratio says "batch vs per call" or "per call vs per call". The synthetic
mode's pycolmap figure is per call (one Python call per track, binding conversions inside the
timed window) and fisheyetri's is one batch call: its ratio is batch vs per call.
``--colmap-model DIR --layers 3`` splits the per-call time instead (per_call_layers());
``--colmap-model DIR --write-rays FILE`` writes its tracks as world rays for ``bench_forward --rays``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Dict, List

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "test" / "python"))

import fisheyetri as ft  # noqa: E402
from fisheyetri import cli  # noqa: E402
from fisheyetri import colmap_model as cm  # noqa: E402
from fisheyetri import retriangulate as rt  # noqa: E402

from colmap_scene import make_scene, write_text_model  # noqa: E402


def rss_mb() -> float:
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def per_call_layers(model_dir: str, rounds: int = 3, max_error_deg: float = 2.0) -> None:
    """--layers: ft.triangulate per track under settings that peel off its layers (METHOD_AUTO at
    max_error_deg; METHOD_ALGEBRAIC at it, the consensus search and restarts with the linear solve;
    METHOD_ALGEBRAIC without outlier handling: lifting, bindings and the linear solve), beside
    pycolmap.estimate_triangulation, in alternated rounds on the same tracks (model_compare's rows),
    one thread, CPU time; prints each round, the least of the rounds and each over pycolmap's."""
    import math

    import pycolmap

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import bench_common
    import model_compare

    model = cm.read_model(model_dir)
    cameras = cm.cameras_for_images(model)
    tr = model_compare._tracks(model, cameras)
    rows, starts, uv, image_of = tr["rows"], tr["starts"], tr["uv"], tr["image_of"]
    previous = ft.getNumThreads()
    ft.setNumThreads(1)

    def params(method: int, deg: float) -> Any:
        p = ft.TriangulationParams()
        p.method = method
        p.maxAngularError = math.radians(deg)
        return p

    settings = [("AUTO", params(int(ft.METHOD_AUTO), max_error_deg)), ("ALGEBRAIC", params(int(ft.METHOD_ALGEBRAIC), max_error_deg)),
                ("ALGEBRAIC without outlier handling", params(int(ft.METHOD_ALGEBRAIC), 0.0))]
    uv_rows, img_rows = np.ascontiguousarray(uv[rows]), image_of[rows]
    calls = [(int(starts[p]), int(starts[p + 1])) for p in range(model.num_points) if starts[p + 1] - starts[p] >= 2]
    ft_calls = [([cameras[i] for i in img_rows[a:b].tolist()], uv_rows[a:b]) for a, b in calls]
    _, cw, cc, opts = bench_common.pycolmap_inputs(model_dir, model, max_error_deg)
    xy = model.p2d_xy[model.track_flat][rows]
    pc_calls = [(xy[a:b], [cw[i] for i in img_rows[a:b].tolist()], [cc[i] for i in img_rows[a:b].tolist()]) for a, b in calls]
    best: Dict[str, float] = {}
    for r in range(rounds):
        line = []
        for name, prm in settings + [("pycolmap", None)]:
            c0 = time.process_time()
            if prm is None:
                for pts, w, c in pc_calls:
                    pycolmap.estimate_triangulation(pts, w, c, opts)
            else:
                for cams, px in ft_calls:
                    ft.triangulate(cams, px, params=prm)
            t = time.process_time() - c0
            best[name] = min(best.get(name, math.inf), t)
            line.append(f"{name} {t:.3f} s")
        print(f"round {r + 1}: " + ", ".join(line))
    ft.setNumThreads(previous)
    print(f"{model_dir}: {len(calls)} calls per setting, least of {rounds} alternated rounds: "
          + ", ".join(f"{k} {v:.3f} s" for k, v in best.items()))
    print("over pycolmap: " + ", ".join(f"{k} {v / best['pycolmap']:.2f}" for k, v in best.items()))


def write_rays(model_dir: str, out: str) -> None:
    """--write-rays FILE: the model's tracks (model_compare's rows: one observation per image, the
    pixels that lift) as world rays, one line per track of two or more views: n, then n times a
    centre and a unit bearing (6 numbers), for `bench_forward --rays FILE`."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import model_compare

    model = cm.read_model(model_dir)
    cameras = cm.cameras_for_images(model)
    tr = model_compare._tracks(model, cameras)
    rows, starts, uv, image_of = tr["rows"], tr["starts"], tr["uv"], tr["image_of"]
    with open(out, "w") as f:
        for p in range(model.num_points):
            a, b = int(starts[p]), int(starts[p + 1])
            if b - a < 2:
                continue
            vals: List[float] = []
            for r in rows[a:b]:
                cam = cameras[image_of[r]]
                w = ft.liftPoints(uv[r][None, :], cam)[0]
                vals += [float(v) for v in np.asarray(cam.center).ravel()] + [float(v) for v in np.asarray(cam.R).T @ w]
            f.write(f"{b - a} " + " ".join(repr(v) for v in vals) + "\n")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--points", type=int, default=20000)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--skip-pycolmap", action="store_true")
    ap.add_argument("--pycolmap-tracks", type=int, default=0,
                    help="run pycolmap on the first N tracks only (0: all); its figures are then per that subset")
    ap.add_argument("--json", default=None)
    ap.add_argument("--inlier-rule", nargs="+", choices=list(cli.INLIER_RULES), default=["at-point-msac"])
    ap.add_argument("--colmap-model", default=None, metavar="DIR",
                    help="a real COLMAP model (binary or text) instead of the synthetic scene: fisheyetri (batch and per "
                         "call) beside pycolmap per call on its tracks, per track-length bin (model_compare.py), one thread")
    ap.add_argument("--layers", type=int, default=0, metavar="ROUNDS",
                    help="with --colmap-model: per call, METHOD_AUTO, METHOD_ALGEBRAIC and METHOD_ALGEBRAIC without outlier "
                         "handling beside pycolmap, in ROUNDS alternated rounds (what each layer of a call costs)")
    ap.add_argument("--write-rays", default=None, metavar="FILE",
                    help="with --colmap-model: write its tracks as world rays for bench_forward --rays FILE, and stop")
    args = ap.parse_args()
    if args.colmap_model and args.write_rays:
        write_rays(args.colmap_model, args.write_rays)
        return 0
    if args.colmap_model and args.layers > 0:
        per_call_layers(args.colmap_model, args.layers)
        return 0
    if args.colmap_model:
        sys.path.insert(0, str(Path(__file__).resolve().parent))
        import model_compare

        fig = model_compare.compare(args.colmap_model, skip_pycolmap=args.skip_pycolmap)
        model_compare.report(fig)
        if args.json:
            with open(args.json, "w") as fj:
                json.dump(fig, fj, indent=2)
        return 0
    import pycolmap

    t = time.perf_counter()
    scene = make_scene(num_points=args.points, seed=args.seed)
    work = tempfile.mkdtemp(prefix="bench_retri_")
    txt, binary, out = os.path.join(work, "txt"), os.path.join(work, "bin"), os.path.join(work, "out")
    book = write_text_model(scene, txt)
    rec = pycolmap.Reconstruction()
    rec.read_text(txt)
    os.makedirs(binary)
    rec.write_binary(binary)
    for extra in ("rigs.bin", "frames.bin"):
        if os.path.exists(os.path.join(binary, extra)):
            os.unlink(os.path.join(binary, extra))
    t_gen = time.perf_counter() - t
    M = len(scene.obs_point)
    used = np.flatnonzero(book["point_id"] >= 0)
    print(f"scene: {len(used)} points in the model, {M} observations ({int(scene.obs_outlier.sum())} outliers, "
          f"{int(scene.obs_beyond90.sum())} beyond 90 degrees), {len(scene.images)} images; made in {t_gen:.1f} s ({work})")

    ids = [im["id"] for im in scene.images]
    obs_key = (np.array(ids)[scene.obs_image] << 32) | book["p2d_idx"]  # (IMAGE_ID, POINT2D_IDX) as one int
    row_of_id = {int(book["point_id"][p]): int(p) for p in used}

    # ---- fisheyetri: phases, then the whole command
    t0, c0 = time.perf_counter(), time.process_time()
    model = cm.read_model(binary)
    t_read, c_read = time.perf_counter() - t0, time.process_time() - c0
    previous = ft.getNumThreads()
    ft.setNumThreads(args.threads)
    t0, c0 = time.perf_counter(), time.process_time()
    res = rt.retriangulate_model(model, int(ft.METHOD_AUTO), 2.0, inlier_rule=cli.INLIER_RULES[args.inlier_rule[0]])
    t_tri, c_tri = time.perf_counter() - t0, time.process_time() - c0
    ft.setNumThreads(previous)
    os.makedirs(out)
    t0, c0 = time.perf_counter(), time.process_time()
    cm.write_model(out, model, res.keep, res.xyz, res.error, res.linked)
    with open(os.path.join(out, "certificates.csv"), "w") as f:
        rt.write_certificates(f, model, res)
    t_write, c_write = time.perf_counter() - t0, time.process_time() - c0
    out2 = os.path.join(work, "out_cli")
    t0 = time.perf_counter()
    code = cli.main(["retriangulate", "--colmap-model", binary, "--out", out2, "--threads", str(args.threads),
                     "--inlier-rule", args.inlier_rule[0], "-q"])
    t_cli = time.perf_counter() - t0
    assert code == 0
    rows = np.array([row_of_id[int(i)] for i in model.point_ids.tolist()])
    kept_rows = rows[res.keep]
    err_ft = np.linalg.norm(res.xyz[res.keep] - scene.points[kept_rows], axis=1)
    err_stored = np.linalg.norm(scene.stored[rows] - scene.points[rows], axis=1)
    # observation-level figures: the model's track elements against the scene's truth
    elem_key = (model.track_image << 32) | model.track_p2d
    sorter = np.argsort(obs_key)
    pos = sorter[np.searchsorted(obs_key, elem_key, sorter=sorter)]
    elem_outlier, elem_beyond = scene.obs_outlier[pos], scene.obs_beyond90[pos] & ~scene.obs_outlier[pos]
    fig = {
        "points": int(len(used)), "observations": int(M), "threads": args.threads,
        "fisheyetri": {
            "recovered": int(len(res.keep)), "mean_3d_error": float(err_ft.mean()), "median_3d_error": float(np.median(err_ft)),
            "outliers_rejected": float(np.mean(~res.linked[elem_outlier])),
            "beyond90_kept": float(np.mean(res.linked[elem_beyond])),
            "exact_rate": float(np.mean(res.exact[res.keep])),
            "seconds_read": t_read, "seconds_triangulate": t_tri, "seconds_write": t_write, "seconds_cli": t_cli,
            "cpu_seconds_triangulate": c_tri, "cpu_seconds_read": c_read, "cpu_seconds_write": c_write, "cpu_seconds_in_solver": res.seconds_triangulate,
        },
        "stored_mean_3d_error": float(err_stored.mean()),
    }

    # ---- pycolmap.estimate_triangulation per track
    if not args.skip_pycolmap:
        t0 = time.perf_counter()
        rb = pycolmap.Reconstruction()
        rb.read_binary(binary)
        cams_from_world = {i: rb.images[i].cam_from_world() for i in rb.images}
        cams = {i: rb.cameras[rb.images[i].camera_id] for i in rb.images}
        opts = pycolmap.EstimateTriangulationOptions()
        opts.ransac.max_error = np.radians(2.0)
        opts.residual_type = pycolmap.TriangulationResidualType.ANGULAR_ERROR
        t_read_pc = time.perf_counter() - t0
        n = model.num_points if args.pycolmap_tracks <= 0 else min(args.pycolmap_tracks, model.num_points)
        xy_all = model.p2d_xy[model.track_flat]
        xyz_pc = np.full((n, 3), np.nan)
        inl_pc = np.zeros(int(model.track_start[n]), bool)
        t_calls = c_calls = 0.0
        t0, c0 = time.perf_counter(), time.process_time()
        img_list = model.track_image.tolist()
        for p in range(n):
            a, b = int(model.track_start[p]), int(model.track_start[p + 1])
            ims = img_list[a:b]
            pts = xy_all[a:b]
            cw = [cams_from_world[i] for i in ims]
            cc = [cams[i] for i in ims]
            tc, cc0 = time.perf_counter(), time.process_time()
            r = pycolmap.estimate_triangulation(pts, cw, cc, opts)
            t_calls += time.perf_counter() - tc
            c_calls += time.process_time() - cc0
            if r is not None:
                xyz_pc[p] = r["xyz"]
                inl_pc[a:b] = r["inliers"]
        t_loop, c_loop = time.perf_counter() - t0, time.process_time() - c0
        # pycolmap's per-call overhead: a noise-free two-view track of the first two images, and
        # fisheyetri's per call (ft.triangulate) on the same track
        sys.path.insert(0, str(Path(__file__).resolve().parent))
        import model_compare

        i0 = int(model.track_image_index[0])  # image rows of the first two observations
        i1 = int(model.track_image_index[1]) if len(img_list) > 1 else i0
        ids0 = [int(model.image_ids[i0]), int(model.image_ids[i1])]
        X = np.asarray(rb.images[ids0[0]].projection_center()) + 5.0 * np.asarray(rb.images[ids0[0]].viewing_direction())
        cw2 = [cams_from_world[i] for i in ids0]
        cc2 = [cams[i] for i in ids0]
        pts2 = [np.asarray(c.img_from_cam(w * X), dtype=np.float64) for c, w in zip(cc2, cw2)]
        pc_overhead = model_compare._overhead(lambda: pycolmap.estimate_triangulation(pts2, cw2, cc2, opts))
        ft_cams = cm.cameras_for_images(model)
        px2 = np.array(pts2) - 0.5
        ft_overhead = model_compare._overhead(lambda: ft.triangulate([ft_cams[i0], ft_cams[i1]], px2, method=int(ft.METHOD_AUTO),
                                                                     maxAngularError=np.radians(2.0)))
        ok = np.all(np.isfinite(xyz_pc), axis=1)
        err_pc = np.linalg.norm(xyz_pc[ok] - scene.points[rows[:n][ok]], axis=1)
        m_el = int(model.track_start[n])
        eo, eb = elem_outlier[:m_el], elem_beyond[:m_el]
        fig["pycolmap"] = {
            "version": pycolmap.__version__, "tracks": int(n), "recovered": int(ok.sum()),
            "mean_3d_error": float(err_pc.mean()) if ok.any() else float("nan"),
            "median_3d_error": float(np.median(err_pc)) if ok.any() else float("nan"),
            "outliers_rejected": float(np.mean(~inl_pc[eo])) if eo.any() else float("nan"),
            "beyond90_kept": float(np.mean(inl_pc[eb])) if eb.any() else float("nan"),
            "seconds_read": t_read_pc, "seconds_calls": t_calls, "seconds_loop": t_loop,
            "cpu_seconds_calls": c_calls, "cpu_seconds_loop": c_loop,
            "cpu_seconds_per_trivial_call": pc_overhead, "fisheyetri_cpu_seconds_per_trivial_call": ft_overhead,
        }
        if n < model.num_points:  # fisheyetri on the same subset, for a like-for-like row
            sub = res.keep[res.keep < n]
            e = np.linalg.norm(res.xyz[sub] - scene.points[rows[sub]], axis=1)
            fig["fisheyetri_on_pycolmap_subset"] = {"recovered": int(len(sub)), "mean_3d_error": float(e.mean())}
    fig["peak_rss_mb"] = rss_mb()

    f = fig["fisheyetri"]
    print(f"\n{'':<34}{'fisheyetri':>14}{'pycolmap':>14}")
    pc = fig.get("pycolmap", {})

    def row(label: str, a: object, b: object) -> None:
        print(f"{label:<34}{a!s:>14}{b!s:>14}")

    row("tracks", len(used), pc.get("tracks", "-"))
    row("points recovered", f["recovered"], pc.get("recovered", "-"))
    row("mean 3-D error", f"{f['mean_3d_error']:.3g}", f"{pc['mean_3d_error']:.3g}" if pc else "-")
    row("median 3-D error", f"{f['median_3d_error']:.3g}", f"{pc['median_3d_error']:.3g}" if pc else "-")
    row("outlier observations rejected", f"{100 * f['outliers_rejected']:.1f}%",
        f"{100 * pc['outliers_rejected']:.1f}%" if pc else "-")
    row("beyond-90-degree obs. kept", f"{100 * f['beyond90_kept']:.1f}%", f"{100 * pc['beyond90_kept']:.1f}%" if pc else "-")
    row("exact (certified) of recovered", f"{100 * f['exact_rate']:.1f}%", "-")
    row("time: read model (s)", f"{f['seconds_read']:.2f}", f"{pc['seconds_read']:.2f}" if pc else "-")
    row("time: triangulate (s)", f"{f['seconds_triangulate']:.2f}", f"{pc['seconds_calls']:.2f}" if pc else "-")
    row("time: write model (s)", f"{f['seconds_write']:.2f}", "-")
    row("time: whole CLI / loop (s)", f"{f['seconds_cli']:.2f}", f"{pc['seconds_loop']:.2f}" if pc else "-")
    row("CPU time: read / write (s)", f"{c_read:.2f} / {c_write:.2f}", "-")
    row("CPU time: triangulate (s)", f"{f['cpu_seconds_triangulate']:.2f}", f"{pc['cpu_seconds_calls']:.2f}" if pc else "-")
    if pc:
        scale = len(used) / pc["tracks"]
        print(f"triangulation ratio pycolmap per call / fisheyetri batch (retriangulate_model: lifting, solve, bookkeeping; "
              f"{args.threads} thread(s)): wall {pc['seconds_calls'] * scale / f['seconds_triangulate']:.2f}, "
              f"CPU {pc['cpu_seconds_calls'] * scale / f['cpu_seconds_triangulate']:.2f}"
              + (" (pycolmap extrapolated from its subset)" if pc["tracks"] < len(used) else ""))
    if pc:
        print(f"per-call overhead on a trivial two-view track: pycolmap {1e6 * pc['cpu_seconds_per_trivial_call']:.1f} us, "
              f"fisheyetri (ft.triangulate) {1e6 * pc['fisheyetri_cpu_seconds_per_trivial_call']:.1f} us; pycolmap's "
              f"{pc['tracks']} calls hold about {pc['cpu_seconds_per_trivial_call'] * pc['tracks']:.2f} s of such overhead")
    if "fisheyetri_on_pycolmap_subset" in fig:
        s = fig["fisheyetri_on_pycolmap_subset"]
        print(f"fisheyetri on pycolmap's {pc['tracks']} tracks: {s['recovered']} recovered, mean 3-D error {s['mean_3d_error']:.3g}")
    print(f"stored model's mean 3-D error {fig['stored_mean_3d_error']:.3g}; peak RSS {fig['peak_rss_mb']:.0f} MB")
    compare_inlier_rules(args, model, scene, rows, elem_outlier, elem_beyond, fig)
    if args.json:
        with open(args.json, "w") as fj:
            json.dump(fig, fj, indent=2)
    import shutil

    shutil.rmtree(work, ignore_errors=True)
    return 0


def compare_inlier_rules(args, model, scene, rows, elem_outlier, elem_beyond, fig) -> None:
    """retriangulate_model with each further --inlier-rule on the same model, beside the run's rule."""
    f = fig["fisheyetri"]
    fig["inlier_rules"] = {args.inlier_rule[0]: {k: f[k] for k in ("recovered", "mean_3d_error", "median_3d_error",
                           "outliers_rejected", "beyond90_kept", "exact_rate", "seconds_triangulate",
                           "cpu_seconds_triangulate")}}
    previous = ft.getNumThreads()
    ft.setNumThreads(args.threads)
    for rule in args.inlier_rule[1:]:
        t0, c0 = time.perf_counter(), time.process_time()
        res = rt.retriangulate_model(model, int(ft.METHOD_AUTO), 2.0, inlier_rule=cli.INLIER_RULES[rule])
        t_tri, c_tri = time.perf_counter() - t0, time.process_time() - c0
        err = np.linalg.norm(res.xyz[res.keep] - scene.points[rows[res.keep]], axis=1)
        fig["inlier_rules"][rule] = {
            "recovered": int(len(res.keep)), "mean_3d_error": float(err.mean()), "median_3d_error": float(np.median(err)),
            "outliers_rejected": float(np.mean(~res.linked[elem_outlier])),
            "beyond90_kept": float(np.mean(res.linked[elem_beyond])), "exact_rate": float(np.mean(res.exact[res.keep])),
            "seconds_triangulate": t_tri, "cpu_seconds_triangulate": c_tri}
    ft.setNumThreads(previous)
    if len(args.inlier_rule) < 2:
        return
    print(f"\ninlier rules on the same model ({args.threads} thread(s); time of retriangulate_model):")
    print(f"{'rule':<16}{'recovered':>10}{'mean err':>10}{'median':>9}{'outl. rej.':>11}{'>90 kept':>9}{'exact':>8}"
          f"{'wall s':>8}{'CPU s':>8}{'CPU / first':>12}")
    base = fig["inlier_rules"][args.inlier_rule[0]]["cpu_seconds_triangulate"]
    for rule, g in fig["inlier_rules"].items():
        print(f"{rule:<16}{g['recovered']:>10}{g['mean_3d_error']:>10.4g}{g['median_3d_error']:>9.4g}"
              f"{100 * g['outliers_rejected']:>10.2f}%{100 * g['beyond90_kept']:>8.2f}%{100 * g['exact_rate']:>7.2f}%"
              f"{g['seconds_triangulate']:>8.2f}{g['cpu_seconds_triangulate']:>8.2f}{g['cpu_seconds_triangulate'] / base:>12.2f}")


if __name__ == "__main__":
    sys.exit(main())
