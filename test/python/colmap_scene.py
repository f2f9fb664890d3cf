# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""A synthetic COLMAP sparse model with known truth, for test_retriangulate.py and
bench/python/bench_retriangulate.py (not a test module).

Cameras (COLMAP ids): 1 OPENCV_FISHEYE of 220 degrees field of view, 2 OPENCV_FISHEYE of 190
degrees, 3 OPENCV, 4 SIMPLE_RADIAL. Images: two of camera 1 placed beside the point cloud with their
axes turned ~95 degrees away from it, so that many of their observations lie beyond 90 degrees from
the axis (COLMAP's lifts are front-hemisphere only, colmap#2521); and two of each other camera,
looking at the cloud. Pixels are projected with fisheyetri (checked against pycolmap for the
perspective models in the test), shifted to COLMAP's convention (+0.5), with Gaussian noise; a
share of the observations of tracks with at least four views are outliers (moved 60-150 px); the
stored XYZ are the truth plus noise (a stale model to improve). Every image also holds a few
point2Ds that belong to no point (POINT3D_ID -1).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, replace
from typing import Dict, List, Tuple

import numpy as np

import fisheyetri as ft

CAMERAS = [
    # (id, model, width, height, COLMAP params)
    (1, "OPENCV_FISHEYE", 1000, 1000, [280.0, 280.0, 500.5, 499.5, 0.01, -0.002, 0.0, 0.0]),
    (2, "OPENCV_FISHEYE", 800, 800, [250.0, 251.0, 400.0, 400.0, 0.02, -0.003, 0.0005, 0.0]),
    (3, "OPENCV", 640, 480, [400.0, 402.0, 320.0, 240.0, -0.05, 0.01, 0.001, -0.0005]),
    (4, "SIMPLE_RADIAL", 640, 480, [450.0, 320.0, 240.0, -0.04]),
]
MAX_THETA = {1: np.radians(110.0), 2: np.radians(95.0)}  # field of view / 2 of the fisheyes


def _look(direction: np.ndarray, up_hint: np.ndarray = np.array([0.0, -1.0, 0.0])) -> np.ndarray:
    """R_cam_from_world whose camera z axis points along direction."""
    z = direction / np.linalg.norm(direction)
    x = np.cross(up_hint, z)
    if np.linalg.norm(x) < 1e-6:
        x = np.cross(np.array([1.0, 0.0, 0.0]), z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return np.stack([x, y, z])


def _rotate(v: np.ndarray, axis: np.ndarray, angle: float) -> np.ndarray:
    axis = axis / np.linalg.norm(axis)
    return v * np.cos(angle) + np.cross(axis, v) * np.sin(angle) + axis * axis.dot(v) * (1 - np.cos(angle))


def _quaternion(R: np.ndarray) -> np.ndarray:
    """QW QX QY QZ of a rotation matrix (w >= 0)."""
    w = np.sqrt(max(0.0, 1.0 + np.trace(R))) / 2
    if w > 1e-6:
        q = np.array([w, (R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w), (R[1, 0] - R[0, 1]) / (4 * w)])
    else:
        i = int(np.argmax(np.diag(R)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = np.sqrt(max(0.0, 1.0 + R[i, i] - R[j, j] - R[k, k])) * 2
        q = np.zeros(4)
        q[0] = (R[k, j] - R[j, k]) / s
        q[1 + i] = s / 4
        q[1 + j] = (R[j, i] + R[i, j]) / s
        q[1 + k] = (R[k, i] + R[i, k]) / s
    q /= np.linalg.norm(q)
    return q if q[0] >= 0 else -q


@dataclass
class Scene:
    points: np.ndarray  # (P, 3) truth
    stored: np.ndarray  # (P, 3) the model's XYZ (truth + noise)
    images: List[Dict]  # id, camera_id, R, t, q, name, centre
    obs_point: np.ndarray  # (M,) point row
    obs_image: np.ndarray  # (M,) image row
    obs_xy: np.ndarray  # (M, 2) COLMAP pixels
    obs_outlier: np.ndarray  # (M,) bool
    obs_beyond90: np.ndarray  # (M,) bool: more than 90 degrees from its camera's axis
    extra_xy: List[np.ndarray]  # per image, point2Ds of no point


def our_camera(cam_id: int, R: np.ndarray, t: np.ndarray) -> ft.Camera:
    """fisheyetri's camera of a COLMAP camera (cx, cy - 0.5) at pose R, t."""
    _, model, w, h, params = next(c for c in CAMERAS if c[0] == cam_id)
    p = list(params)
    cx = 1 if model == "SIMPLE_RADIAL" else 2
    p[cx] -= 0.5
    p[cx + 1] -= 0.5
    return ft.Camera(model=model, params=np.array(p), R=R, t=t, imageSize=(w, h))


def make_scene(num_points: int = 300, seed: int = 0, outlier_rate: float = 0.04, noise_px: float = 0.3,
               keep_prob: float = 0.75, stored_noise: float = 0.05) -> Scene:
    rng = np.random.default_rng(seed)
    P = num_points
    X = np.column_stack([rng.uniform(-2, 2, P), rng.uniform(-2, 2, P), rng.uniform(4, 8, P)])
    centre = np.array([0.0, 0.0, 6.0])
    images = []
    layout = [  # (camera id, position)
        (1, np.array([-3.5, 0.3, 6.0])), (1, np.array([3.5, -0.3, 5.5])),
        (2, np.array([-1.5, 0.5, 0.0])), (2, np.array([1.5, -0.5, 0.5])),
        (3, np.array([-0.8, 0.2, -1.0])), (3, np.array([0.9, 0.4, -0.5])),
        (4, np.array([0.0, -0.9, -1.5])), (4, np.array([-0.3, 1.0, -0.8])),
    ]
    for k, (cid, C) in enumerate(layout):
        d = centre - C
        if cid == 1:  # axis turned 95 degrees away from the cloud: half of it behind the image plane
            d = _rotate(d, np.array([0.0, 1.0, 0.0]) if k % 2 == 0 else np.array([0.0, -1.0, 0.0]), np.radians(95.0))
        R = _look(d)
        t = -R @ C
        images.append({"id": 10 + 3 * k, "camera_id": cid, "R": R, "t": t, "q": _quaternion(R), "name": f"img_{k:02d}.png",
                       "centre": C})
    obs_p, obs_i, obs_xy, beyond = [], [], [], []
    for i, im in enumerate(images):
        cam = our_camera(im["camera_id"], im["R"], im["t"])
        Xc = X @ im["R"].T + im["t"]
        theta = np.arccos(np.clip(Xc[:, 2] / np.linalg.norm(Xc, axis=1), -1, 1))
        uv, st = ft.projectPoints(X, cam, return_status=True)
        uv = np.asarray(uv).reshape(-1, 2)
        w, h = cam.imageSize
        ok = (np.asarray(st).reshape(-1) == int(ft.LIFT_OK)) & np.all(np.isfinite(uv), axis=1)
        ok &= (uv[:, 0] > 2) & (uv[:, 0] < w - 3) & (uv[:, 1] > 2) & (uv[:, 1] < h - 3)
        ok &= theta < MAX_THETA.get(im["camera_id"], np.radians(80.0))
        ok &= rng.uniform(size=P) < keep_prob
        idx = np.flatnonzero(ok)
        obs_p.append(idx)
        obs_i.append(np.full(len(idx), i))
        obs_xy.append(uv[idx] + 0.5 + rng.normal(0, noise_px, (len(idx), 2)))
        beyond.append(theta[idx] > np.pi / 2)
    obs_point = np.concatenate(obs_p)
    obs_image = np.concatenate(obs_i)
    xy = np.concatenate(obs_xy)
    obs_beyond = np.concatenate(beyond)
    # Points seen fewer than twice: not in the model.
    count = np.bincount(obs_point, minlength=P)
    seen = obs_point[count[obs_point] >= 2]
    keep_rows = count[obs_point] >= 2
    obs_point, obs_image, xy, obs_beyond = obs_point[keep_rows], obs_image[keep_rows], xy[keep_rows], obs_beyond[keep_rows]
    del seen
    # Outliers: only in tracks of >= 4 views, at most one per track, moved 60-150 px inside the image.
    count = np.bincount(obs_point, minlength=P)
    outlier = np.zeros(len(obs_point), bool)
    n_out = int(round(outlier_rate * len(obs_point)))
    # one random row of each track with >= 4 views (vectorized), then n_out of those
    perm = rng.permutation(np.flatnonzero(count[obs_point] >= 4))
    _, first = np.unique(obs_point[perm], return_index=True)
    chosen = rng.permutation(perm[first])
    size = np.array([[next(c[2] for c in CAMERAS if c[0] == im["camera_id"]),
                      next(c[3] for c in CAMERAS if c[0] == im["camera_id"])] for im in images], dtype=float)
    todo = chosen.copy()
    for _ in range(20):  # moved 60-150 px in a random direction; retried while it leaves the image
        if len(todo) == 0 or outlier.sum() >= n_out:
            break
        a = rng.uniform(0, 2 * np.pi, len(todo))
        new = xy[todo] + rng.uniform(60, 150, len(todo))[:, None] * np.column_stack([np.cos(a), np.sin(a)])
        wh = size[obs_image[todo]]
        ok = np.all((new > 5) & (new < wh - 5), axis=1)
        ok &= np.cumsum(ok) <= n_out - int(outlier.sum())
        xy[todo[ok]] = new[ok]
        outlier[todo[ok]] = True
        todo = todo[~ok]
    extra = []
    for im in images:
        w, h = next((c[2], c[3]) for c in CAMERAS if c[0] == im["camera_id"])
        extra.append(np.column_stack([rng.uniform(0, w, 3), rng.uniform(0, h, 3)]))
    stored = X + rng.normal(0, stored_noise, X.shape)
    return Scene(X, stored, images, obs_point, obs_image, xy, outlier, obs_beyond, extra)


def with_repeated_images(scene: Scene, bad_first: bool, seed: int = 11, share: float = 0.3,
                         offset_px: Tuple[float, float] = (8.0, 40.0)) -> Tuple[Scene, np.ndarray]:
    """The scene with the same image twice in `share` of its outlier-free tracks of four or more views
    (COLMAP allows two point2Ds of one image in a track): a copy of one observation, moved offset_px in
    a random direction (kept inside the image), placed just before the good one (bad_first, so that a
    keep-first rule solves the bad one) or just after it. Returns the new scene and, per added pair,
    its rows (good, bad)."""
    rng = np.random.default_rng(seed)
    P = len(scene.points)
    count = np.bincount(scene.obs_point, minlength=P)
    has_outlier = np.bincount(scene.obs_point[scene.obs_outlier], minlength=P) > 0
    ok_tracks = np.flatnonzero((count >= 4) & ~has_outlier)
    tracks = rng.choice(ok_tracks, int(share * len(ok_tracks)), replace=False)
    perm = rng.permutation(np.flatnonzero(np.isin(scene.obs_point, tracks)))
    _, first = np.unique(scene.obs_point[perm], return_index=True)
    rows = np.sort(perm[first])  # one random observation of each chosen track
    size = {c[0]: (c[2], c[3]) for c in CAMERAS}
    wh = np.array([size[scene.images[i]["camera_id"]] for i in scene.obs_image[rows]], dtype=float).reshape(-1, 2)
    a = rng.uniform(0, 2 * np.pi, len(rows))
    bad_xy = scene.obs_xy[rows] + rng.uniform(*offset_px, len(rows))[:, None] * np.column_stack([np.cos(a), np.sin(a)])
    bad_xy = np.clip(bad_xy, 5, wh - 5)
    M = len(scene.obs_point)
    # new row order: every old row, with the copy of rows[j] inserted before (or after) it
    src = np.concatenate([np.arange(M), rows])
    slot = np.concatenate([2 * np.arange(M) + 1, 2 * rows + (0 if bad_first else 2)])
    order = np.argsort(slot, kind="stable")
    src = src[order]
    is_bad = order >= M
    xy = scene.obs_xy[src].copy()
    xy[is_bad] = bad_xy[order[is_bad] - M]
    new = replace(scene, obs_point=scene.obs_point[src], obs_image=scene.obs_image[src], obs_xy=xy,
                  obs_outlier=scene.obs_outlier[src] & ~is_bad, obs_beyond90=scene.obs_beyond90[src])
    pos = np.empty(M + len(rows), np.int64)
    pos[order] = np.arange(len(order))
    return new, np.column_stack([pos[rows], pos[M + np.arange(len(rows))]])


def write_text_model(scene: Scene, folder: str, point_ids: np.ndarray = None) -> Dict[str, np.ndarray]:
    """cameras.txt, images.txt, points3D.txt of the scene (points seen twice or more). Returns the
    bookkeeping: point3D id of each point row (-1 unused), and each observation's POINT2D_IDX."""
    os.makedirs(folder, exist_ok=True)
    P = len(scene.points)
    used = np.unique(scene.obs_point)
    pid = np.full(P, -1, np.int64)
    pid[used] = point_ids if point_ids is not None else 1 + 2 * np.arange(len(used))  # sparse ids
    with open(os.path.join(folder, "cameras.txt"), "w") as f:
        f.write("# Camera list with one line of data per camera:\n")
        for cid, model, w, h, params in CAMERAS:
            f.write(f"{cid} {model} {w} {h} " + " ".join(repr(float(p)) for p in params) + "\n")
    p2d_idx = np.zeros(len(scene.obs_point), np.int64)
    with open(os.path.join(folder, "images.txt"), "w") as f:
        f.write("# Image list with two lines of data per image:\n")
        for i, im in enumerate(scene.images):
            rows = np.flatnonzero(scene.obs_image == i)
            # point2Ds: the extra ones first, then the observations (a shuffled order)
            q, t = im["q"], im["t"]
            f.write(f"{im['id']} " + " ".join(repr(float(v)) for v in [*q, *t]) + f" {im['camera_id']} {im['name']}\n")
            items = [f"{x!r} {y!r} -1" for x, y in scene.extra_xy[i].tolist()]
            p2d_idx[rows] = len(scene.extra_xy[i]) + np.arange(len(rows))
            items += [f"{x!r} {y!r} {k}" for (x, y), k in zip(scene.obs_xy[rows].tolist(), pid[scene.obs_point[rows]].tolist())]
            f.write(" ".join(items) + "\n")
    order = np.argsort(scene.obs_point, kind="stable")
    starts = np.searchsorted(scene.obs_point[order], used)
    ends = np.searchsorted(scene.obs_point[order], used, side="right")
    with open(os.path.join(folder, "points3D.txt"), "w") as f:
        f.write("# 3D point list with one line of data per point:\n")
        img_ids = np.array([im["id"] for im in scene.images])[scene.obs_image[order]].tolist()
        elems = [f"{a} {b}" for a, b in zip(img_ids, p2d_idx[order].tolist())]
        lines = []
        for p, a, b in zip(used.tolist(), starts.tolist(), ends.tolist()):
            X = scene.stored[p].tolist()
            lines.append(f"{pid[p]} {X[0]!r} {X[1]!r} {X[2]!r} 200 100 50 1.5 " + " ".join(elems[a:b]) + "\n")
            if len(lines) >= 65536:
                f.write("".join(lines))
                lines = []
        f.write("".join(lines))
    return {"point_id": pid, "p2d_idx": p2d_idx}
