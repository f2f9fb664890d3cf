# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""The hard tail (issue 28) beside pycolmap: a synthetic forward-moving video as a COLMAP binary
model, re-triangulated by fisheyetri and by pycolmap.estimate_triangulation on the same tracks in
the same process (model_compare.py: per track-length bin, certified share, certifiedBy, mean and
worst CPU per point; batch and per-call totals; each tool's per-call overhead).

The video: --frames frames of one camera (SIMPLE_RADIAL f = 161 px, 802 x 658, k = -0.01: the
wide-angle lens of the real model in issue 28; or --lens fisheye: OPENCV_FISHEYE, f = 161 px,
equidistant) moving forward by one step per frame, with a lateral wobble of --wobble steps (std,
per frame) and 1 degree of rotation jitter. Each point is tracked over 10 to 40 consecutive frames
with 1 to 6 degrees of parallax over its window, 0.5 to 2 px of noise per track, one observation
in ten three times noisier.

    nice build/venv/bin/python bench/python/bench_forward.py --points 3000
    nice build/venv/bin/python bench/python/bench_forward.py --points 3000 --lens fisheye
    nice build/venv/bin/python bench/python/bench_forward.py --points 3000 --rounds 5

--rounds K times the two batches and pycolmap's calls K times, alternated, and prints each round's
AUTO batch / pycolmap ratio with their median and worst (the shared machine's noise).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import model_compare  # noqa: E402

W, H, F = 802, 658, 161.0


def _quat(R: np.ndarray) -> np.ndarray:
    """(w, x, y, z) of a rotation matrix."""
    w = np.sqrt(max(0.0, 1.0 + R[0, 0] + R[1, 1] + R[2, 2])) / 2.0
    x = np.copysign(np.sqrt(max(0.0, 1.0 + R[0, 0] - R[1, 1] - R[2, 2])) / 2.0, R[2, 1] - R[1, 2])
    y = np.copysign(np.sqrt(max(0.0, 1.0 - R[0, 0] + R[1, 1] - R[2, 2])) / 2.0, R[0, 2] - R[2, 0])
    z = np.copysign(np.sqrt(max(0.0, 1.0 - R[0, 0] - R[1, 1] + R[2, 2])) / 2.0, R[1, 0] - R[0, 1])
    q = np.array([w, x, y, z])
    return q / np.linalg.norm(q)


def _rot(rng: np.random.Generator, sigma: float) -> np.ndarray:
    a = rng.normal(0.0, sigma, 3)
    t = np.linalg.norm(a)
    if t == 0:
        return np.eye(3)
    k = a / t
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(t) * K + (1 - np.cos(t)) * K @ K


def make_video_model(folder: str, points: int, frames: int, lens: str, wobble: float, seed: int) -> None:
    import pycolmap

    rng = np.random.default_rng(seed)
    if lens == "wide":
        cam = pycolmap.Camera(model="SIMPLE_RADIAL", width=W, height=H, params=[F, W / 2, H / 2, -0.01])
        cam_line, max_axis = f"1 SIMPLE_RADIAL {W} {H} {F} {W / 2} {H / 2} -0.01", 60.0
    else:
        cam = pycolmap.Camera(model="OPENCV_FISHEYE", width=W, height=H, params=[F, F, W / 2, H / 2, 0, 0, 0, 0])
        cam_line, max_axis = f"1 OPENCV_FISHEYE {W} {H} {F} {F} {W / 2} {H / 2} 0 0 0 0", 85.0
    step = 1.0
    C = np.column_stack([wobble * step * rng.normal(size=frames), wobble * step * rng.normal(size=frames), step * np.arange(frames)])
    R = [_rot(rng, np.radians(1.0)) for _ in range(frames)]  # world from camera (looking along +z)
    obs = [[] for _ in range(frames)]  # per image: (x, y, point id)
    tracks, xyz = [], []
    while len(tracks) < points:
        n = int(rng.integers(10, 41))
        k0 = int(rng.integers(0, frames - n + 1))
        window = range(k0, k0 + n)
        par = np.radians(rng.uniform(1.0, 6.0))
        phi, az = np.radians(rng.uniform(8.0, max_axis)), rng.uniform(0, 2 * np.pi)
        mid = C[k0 + n // 2]
        d = R[k0 + n // 2] @ np.array([np.sin(phi) * np.cos(az), np.sin(phi) * np.sin(az), np.cos(phi)])
        X = mid + (n - 1) * step * np.sin(phi) / par * d
        sigma = rng.uniform(0.5, 2.0)
        px = []
        ok = True
        for k in window:
            Xc = R[k].T @ (X - C[k])
            if Xc[2] <= 1e-6 or np.degrees(np.arccos(Xc[2] / np.linalg.norm(Xc))) > max_axis + 5:
                ok = False
                break
            p = np.asarray(cam.img_from_cam(Xc[None, :]), dtype=np.float64)[0]
            p = p + sigma * (3.0 if rng.uniform() < 0.1 else 1.0) * rng.normal(size=2)
            if not (0 <= p[0] < W and 0 <= p[1] < H):
                ok = False
                break
            px.append((k, p))
        if not ok:
            continue
        pid = len(tracks) + 1
        track = []
        for k, p in px:
            track.append((k + 1, len(obs[k])))
            obs[k].append((float(p[0]), float(p[1]), pid))
        tracks.append(track)
        xyz.append([float(v) for v in X])
    txt = os.path.join(folder, "txt")
    os.makedirs(txt)
    with open(os.path.join(txt, "cameras.txt"), "w") as f:
        f.write(cam_line + "\n")
    with open(os.path.join(txt, "images.txt"), "w") as f:
        for k in range(frames):
            Rcw = R[k].T
            t = -Rcw @ C[k]
            q = _quat(Rcw)
            f.write(f"{k + 1} " + " ".join(repr(float(v)) for v in [*q, *t]) + f" 1 frame_{k:04d}.png\n")
            f.write(" ".join(f"{x!r} {y!r} {p}" for x, y, p in obs[k]) + "\n")
    with open(os.path.join(txt, "points3D.txt"), "w") as f:
        for i, (X, tr) in enumerate(zip(xyz, tracks)):
            f.write(f"{i + 1} {X[0]!r} {X[1]!r} {X[2]!r} 128 128 128 1.0 " + " ".join(f"{a} {b}" for a, b in tr) + "\n")
    rec = pycolmap.Reconstruction()
    rec.read_text(txt)
    binary = os.path.join(folder, "bin")
    os.makedirs(binary)
    rec.write_binary(binary)
    for extra in ("rigs.bin", "frames.bin"):
        if os.path.exists(os.path.join(binary, extra)):
            os.unlink(os.path.join(binary, extra))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--points", type=int, default=3000)
    ap.add_argument("--frames", type=int, default=137)
    ap.add_argument("--lens", choices=["wide", "fisheye"], default="wide")
    ap.add_argument("--wobble", type=float, default=0.05, help="lateral wobble of the path per frame, in steps (std)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--skip-pycolmap", action="store_true")
    ap.add_argument("--rounds", type=int, default=1,
                    help="time the two batches and pycolmap's calls in this many alternated rounds (median and worst ratio)")
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    work = tempfile.mkdtemp(prefix="bench_forward_")
    try:
        make_video_model(work, args.points, args.frames, args.lens, args.wobble, args.seed)
        fig = model_compare.compare(os.path.join(work, "bin"), skip_pycolmap=args.skip_pycolmap, rounds=max(1, args.rounds))
        fig["model"] = f"synthetic forward video ({args.lens}, {args.frames} frames, wobble {args.wobble} steps, seed {args.seed})"
        model_compare.report(fig)
        solved = sum(r["solved"] for r in fig["bins"])
        cert = sum(r["certified"] * r["solved"] for r in fig["bins"] if r["solved"])
        pc = fig["pc_per_call_cpu"]
        print(f"bars (issue 28): certified {100 * cert / max(solved, 1):.2f}% of solved points (>= 99.5%); "
              f"AUTO/ALGEBRAIC batch CPU {fig['ft_auto_batch_cpu'] / fig['ft_algebraic_batch_cpu']:.2f} (<= 3); "
              f"AUTO batch / pycolmap {fig['ft_auto_batch_cpu'] / pc if pc else float('nan'):.2f} (<= 1, batch vs per call); "
              f"slowest call {fig['ft_worst_call_ms']:.2f} ms (<= 5 ms)")
        model_compare.report_rounds(fig)
        if args.json:
            with open(args.json, "w") as f:
                json.dump(fig, f, indent=2)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
