#!/usr/bin/env python3
# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""The papers' pictures as PNG (matplotlib, Agg): Chesi, TAC 2014 / MVA 2013.

    python samples/python/figures.py [--out-dir build/figures] [--only fig1,fig2,hist]
        [--methods all] [--systems 10] [--cameras 4] [--count 500] [--wadham-points N] [--seed 2014]

Writes
  fig1a_synthetic_systems.png     Fig. 1: cameras and scene points of --systems synthetic systems in 3-D
  fig1b_image_projections.png     Fig. 1: their image projections with the visible-region boundary
  fig2_wadham.png                 Fig. 2: Wadham College, VGG's p3d and the METHOD_SDP / LOCAL points
  hist_errors.png                 3-D and reprojection error histograms per method (synthetic protocol)

--methods (SDP, LOCAL, ALGEBRAIC, AUTO; default all) selects the methods of the histograms and of
the Wadham figures' printed summary.

Needs the fisheyetri package and matplotlib (pip install '.[plots]').
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

import fisheyetri as ft
import paper_figures
from sample_util import parse_methods
from wadham_protocol import WadhamResult, wadham_experiment

ROOT = Path(__file__).resolve().parents[2]


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out-dir", default=str(ROOT / "build" / "figures"))
    p.add_argument("--only", default="fig1,fig2,hist", help="comma-separated: fig1, fig2, hist")
    p.add_argument("--methods", default="all", help="comma-separated: SDP, LOCAL, ALGEBRAIC, AUTO; all = every one")
    p.add_argument("--systems", type=int, default=10, help="Fig. 1: synthetic systems shown")
    p.add_argument("--cameras", type=int, default=4, help="Fig. 1 and histograms: cameras per system")
    p.add_argument("--count", type=int, default=500, help="histograms: synthetic systems per method")
    p.add_argument("--image-noise", type=float, default=1.0, help="histograms: eta_IN (px)")
    p.add_argument("--calibration-error", type=float, default=1.0, help="histograms: eta_CE (percent)")
    p.add_argument("--wadham-data", default=str(ROOT / "data" / "vgg-wadham-college"))
    p.add_argument("--wadham-points", type=int, default=None, help="Fig. 2: only the first N tracks (default all)")
    p.add_argument("--wadham-protocol", choices=("TAC", "MVA"), default="TAC")
    p.add_argument("--seed", type=int, default=2014)
    args = p.parse_args(argv)
    only = {s.strip().lower() for s in args.only.split(",") if s.strip()}
    unknown = only - {"fig1", "fig2", "hist"}
    if unknown:
        p.error(f"unknown figure(s): {', '.join(sorted(unknown))}")
    try:
        methods = parse_methods(args.methods)
    except ValueError as e:
        p.error(str(e))
    out = Path(args.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []

    if "fig1" in only:
        written.append(paper_figures.figure_synthetic_systems(str(out / "fig1a_synthetic_systems.png"),
                                                              systems=args.systems, num_cameras=args.cameras, seed=args.seed))
        written.append(paper_figures.figure_image_projections(str(out / "fig1b_image_projections.png"),
                                                              systems=args.systems, num_cameras=args.cameras, seed=args.seed))
    if "fig2" in only:
        t0 = time.perf_counter()
        wad = [m for m in ("SDP", "LOCAL") if m in methods]
        res = wadham_experiment(args.wadham_data, methods=wad + [m for m in methods if m not in wad],
                                protocol=args.wadham_protocol, seed=args.seed, max_points=args.wadham_points)
        print(f"Wadham ({args.wadham_protocol}, {len(res.truth)} points, {time.perf_counter() - t0:.1f} s):")
        for name in res.errors:
            st = res.status[name]
            print(f"  {name:<10} mean 3-D error {np.nanmean(res.errors[name]):.4f}  OK {np.mean(st == ft.STATUS_OK) * 100:.1f}%"
                  f"  exact {np.mean(res.exact[name]) * 100:.1f}%  ({res.seconds[name]:.2f} s)")
        shown = WadhamResult(truth=res.truth, p3d=res.p3d, perspective=res.perspective, generalized=res.generalized,
                             estimates={m: res.estimates[m] for m in wad}, status={m: res.status[m] for m in wad},
                             exact={m: res.exact[m] for m in wad}, errors={m: res.errors[m] for m in wad},
                             protocol=res.protocol)
        written.append(paper_figures.figure_wadham(str(out / "fig2_wadham.png"), shown))
    if "hist" in only:
        t0 = time.perf_counter()
        errs = paper_figures.synthetic_errors(methods, count=args.count, num_cameras=args.cameras, image_noise=args.image_noise,
                                      calibration_error=args.calibration_error, seed=args.seed)
        print(f"synthetic protocol ({args.count} systems, n = {args.cameras}, eta_IN = {args.image_noise:g} px, "
              f"eta_CE = {args.calibration_error:g}%, {time.perf_counter() - t0:.1f} s):")
        for name, e in errs.items():
            print(f"  {name:<10} mean 3-D error {np.nanmean(e['3d']):.4f}  mean reprojection vs truth "
                  f"{np.nanmean(e['reproj']):.4f} px  exact {np.mean(e['exact']) * 100:.1f}%")
        title = (f"Synthetic protocol: {args.count} systems, n = {args.cameras}, eta_IN = {args.image_noise:g} px, "
                 f"eta_CE = {args.calibration_error:g}% (seed {args.seed})")
        written.append(paper_figures.figure_error_histograms(str(out / "hist_errors.png"), errs, title=title))
    for w in written:
        print("wrote", w)
    return 0


if __name__ == "__main__":
    sys.exit(main())
