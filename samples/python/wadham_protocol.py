# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""The Wadham College real-data protocol of ``samples/wadham.cpp`` (Chesi TAC 2014 Sec. IV-B,
MVA 2013 Sec. 3.2), in numpy, for the figures: decomposed perspective cameras, perspective DLT
truth, generalized cameras, the protocol's corruption and the triangulation by each method.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

import fisheyetri as ft
from sample_util import method_code

__all__ = ["WadhamResult", "wadham_experiment"]


def _read_numbers(path: str) -> np.ndarray:
    with open(path) as f:
        return np.array([float(x) for x in f.read().split()])


def _nearest_rotation(M: np.ndarray) -> np.ndarray:
    U, _, Vt = np.linalg.svd(M)
    R = U @ Vt
    if np.linalg.det(R) < 0:
        R = U @ np.diag([1.0, 1.0, -1.0]) @ Vt
    return R


def _decompose(P: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """P = K [R | -R C] by RQ of the left 3x3 (positive diagonal of K); returns K, R, C."""
    M = P[:, :3]
    # RQ through QR of the row-reversed transpose.
    Pr = np.flipud(np.eye(3))
    Q, U = np.linalg.qr((Pr @ M).T)
    K = Pr @ U.T @ Pr
    R = Pr @ Q.T
    S = np.diag(np.sign(np.diag(K)))
    K, R = K @ S, S @ R
    K = K / K[2, 2]
    C = -np.linalg.solve(M, P[:, 3])
    return K, _nearest_rotation(R), C


def _dlt(Ps: Sequence[np.ndarray], px: Sequence[np.ndarray]) -> np.ndarray:
    """Hartley-normalized homogeneous n-view DLT (as wadham.cpp)."""
    T = np.array([[1 / 512, 0, -1.0], [0, 1 / 512, -384 / 512], [0, 0, 1]])
    A = []
    for P, x in zip(Ps, px):
        Pn = T @ P
        Pn = Pn / np.linalg.norm(Pn)
        xn = T @ np.array([x[0], x[1], 1.0])
        A.append(xn[0] * Pn[2] - Pn[0])
        A.append(xn[1] * Pn[2] - Pn[1])
    _, _, Vt = np.linalg.svd(np.array(A))
    h = Vt[-1]
    return h[:3] / h[3]


@dataclass
class WadhamResult:
    truth: np.ndarray  # (P, 3) true points (DLT in the perspective cameras)
    p3d: np.ndarray  # (P, 3) VGG's reconstruction
    perspective: List[ft.Camera]
    generalized: List[ft.Camera]  # true generalized cameras
    cameras: List[ft.Camera] = field(default_factory=list)  # the given (calibration-corrupted) cameras
    estimates: Dict[str, np.ndarray] = field(default_factory=dict)  # method -> (P, 3)
    status: Dict[str, np.ndarray] = field(default_factory=dict)
    exact: Dict[str, np.ndarray] = field(default_factory=dict)
    errors: Dict[str, np.ndarray] = field(default_factory=dict)  # method -> (P,) 3-D error
    seconds: Dict[str, float] = field(default_factory=dict)
    protocol: str = "TAC"


def wadham_experiment(data_dir: str, methods: Sequence[str] = ("SDP", "LOCAL", "ALGEBRAIC", "AUTO"), protocol: str = "TAC",
                      shift: float = 0.25, xi: float = 0.5, seed: int = 2014, max_points: Optional[int] = None) -> WadhamResult:
    """The real-data protocol of samples/wadham.cpp in numpy: decomposed perspective cameras, DLT
    truth, generalized cameras (xi, centres moved by shift x median depth along the axis), the
    protocol's corruption (TAC: eta_IN = eta_CE = 0.2, rotation entries; MVA: eta = 1, rotation
    vector; the cameras from fisheyetri.perturbCalibration, as the C++ sample's, the pixel noise
    from numpy's generator), and triangulatePoints with each method on every view that sees a point."""
    V = 5
    Ps, cams, corners = [], [], []
    for k in range(1, V + 1):
        P = _read_numbers(os.path.join(data_dir, f"{k:03d}.P")).reshape(3, 4)
        if np.linalg.det(P[:, :3]) < 0:
            P = -P
        K, R, C = _decompose(P)
        Ps.append(P)
        cams.append(ft.Camera(K=K, xi=0.0, R=R, t=-(R @ C), imageSize=(1024, 768)))
        corners.append(_read_numbers(os.path.join(data_dir, f"{k:03d}.corners")).reshape(-1, 2))
    tracks = []
    with open(os.path.join(data_dir, "nview-corners")) as f:
        for line in f:
            tok = line.split()
            if tok:
                tracks.append([-1 if t == "*" else int(t) for t in tok])
    idx = np.array(tracks)
    if max_points is not None:
        idx = idx[:max_points]
    P_ = len(idx)
    p3d = _read_numbers(os.path.join(data_dir, "p3d")).reshape(-1, 3)[:P_]
    truth = np.array([
        _dlt([Ps[v] for v in range(V) if idx[p, v] >= 0], [corners[v][idx[p, v]] for v in range(V) if idx[p, v] >= 0])
        for p in range(P_)
    ])
    seen = idx >= 0
    gen = []
    true_px = np.full((P_, V, 2), np.nan)
    for v, c in enumerate(cams):
        depth = (c.R @ truth[seen[:, v]].T).T[:, 2] + c.t[2]
        s = shift * float(np.sort(depth)[len(depth) // 2])
        C = c.center + s * c.R[2]
        g = ft.Camera(K=c.K, xi=xi, R=c.R, t=-(c.R @ C))
        gen.append(g)
        true_px[seen[:, v], v] = ft.projectPoints(truth[seen[:, v]], g)
    eta_in, eta_ce, rotation = ((0.2, 0.2, ft.ROTATION_ENTRIES_REORTHONORMALIZED) if protocol == "TAC"
                                else (1.0, 1.0, ft.ROTATION_ANGLES))
    corrupted = ft.perturbCalibration(gen, eta_ce, rotationPerturbation=rotation, seed=seed, index=0, perturbSkew=True)
    px = true_px + np.random.default_rng(seed).uniform(-eta_in, eta_in, size=true_px.shape)
    res = WadhamResult(truth=truth, p3d=p3d, perspective=cams, generalized=gen, cameras=corrupted, protocol=protocol)
    for name in methods:
        code = method_code(name)
        t0 = time.perf_counter()
        b = ft.triangulatePoints(corrupted, px, method=code)
        res.seconds[name] = time.perf_counter() - t0
        res.estimates[name] = np.asarray(b.points)
        res.status[name] = np.asarray(b.status)
        res.exact[name] = np.asarray(b.exact)
        res.errors[name] = np.linalg.norm(res.estimates[name] - truth, axis=1)
    return res
