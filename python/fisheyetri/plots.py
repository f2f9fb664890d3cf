"""Pictures of the papers' experiments (matplotlib, PNG through the Agg canvas; no pyplot state).

- :func:`figure_synthetic_systems` and :func:`figure_image_projections`: Fig. 1 of Chesi (TAC 2014,
  MVA 2013): cameras and scene points in 3-D for a few synthetic vision systems, and their image
  projections with the boundary of each camera's visible region (rays at the field-of-view limit,
  projected through the unified model).
- :func:`wadham_experiment` and :func:`figure_wadham`: Fig. 2: the Wadham College points (VGG's
  ``p3d``) and the points triangulated in the generalized cameras of the real-data protocol
  (the logic of ``samples/wadham.cpp``, in numpy).
- :func:`synthetic_errors` and :func:`figure_error_histograms`: 3-D and reprojection error
  histograms per method on the synthetic protocol.

matplotlib is an optional dependency (``pip install 'fisheyetri[plots]'``).
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

import fisheyetri as ft

__all__ = [
    "visible_region_boundary",
    "figure_synthetic_systems",
    "figure_image_projections",
    "WadhamResult",
    "wadham_experiment",
    "figure_wadham",
    "synthetic_errors",
    "figure_error_histograms",
    "METHOD_COLORS",
]

METHOD_COLORS = {"SDP": "tab:blue", "LOCAL": "tab:orange", "ALGEBRAIC": "tab:green", "AUTO": "tab:purple"}
PAPER_K = np.array([[300.0, 0.0, 600.0], [0.0, 200.0, 400.0], [0.0, 0.0, 1.0]])


def _figure(width: float, height: float) -> Any:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=100)
    FigureCanvasAgg(fig)
    return fig


def _save(fig: Any, path: str, dpi: int = 110) -> str:
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fig.savefig(path, dpi=dpi, format="png")
    return path


# ----------------------------------------------------------------------------- Fig. 1


def visible_region_boundary(camera: ft.Camera, max_angle: float, samples: int = 721) -> np.ndarray:
    """Pixels of the rays at max_angle (radians) from the optical axis, all around: the boundary of
    the region where the camera sees rays within max_angle. Built by projecting world points on
    those rays (at unit distance from the centre) through the camera: (samples, 2), NaN rows where
    the model cannot image the ray (max_angle beyond camera.maxRayAngle())."""
    phi = np.linspace(0.0, 2.0 * math.pi, samples)
    s, c = math.sin(max_angle), math.cos(max_angle)
    rays_cam = np.column_stack([s * np.cos(phi), s * np.sin(phi), np.full_like(phi, c)])
    R, t = camera.R, camera.t
    world = (R.T @ (rays_cam - t).T).T  # X_cam = R X + t  =>  X = R^T (X_cam - t)
    return ft.projectPoints(world, camera)


def _camera_glyph(ax: Any, cam: ft.Camera, size: float, color: str) -> None:
    """A camera in 3-D: its centre and a small pyramid along the optical axis."""
    C = cam.center
    R = cam.R  # rows: camera axes in world coordinates
    x, y, z = R[0], R[1], R[2]
    corners = [C + size * (z + 0.5 * a * x + 0.35 * b * y) for a, b in ((1, 1), (-1, 1), (-1, -1), (1, -1))]
    for p in corners:
        ax.plot(*zip(C, p), color=color, lw=0.8)
    ring = corners + [corners[0]]
    ax.plot([p[0] for p in ring], [p[1] for p in ring], [p[2] for p in ring], color=color, lw=0.8)


def _synthetic_instances(count: int, num_cameras: int, seed: int, xi: float, max_ray_angle_deg: float,
                         image_noise: float = 0.0, calibration_error: float = 0.0) -> List[Any]:
    return [
        ft.makeSyntheticInstance(numCameras=num_cameras, imageNoise=image_noise, calibrationError=calibration_error,
                                 xi=xi, maxRayAngleDeg=max_ray_angle_deg, seed=seed, index=k)
        for k in range(count)
    ]


def figure_synthetic_systems(path: str, systems: int = 10, num_cameras: int = 4, seed: int = 2014, xi: float = 0.5,
                             max_ray_angle_deg: float = 90.0) -> str:
    """Fig. 1 (a): each synthetic vision system in 3-D: the scene point (red star), the camera
    centres with their orientation (pyramids along the optical axes) and the rays to the point."""
    inst = _synthetic_instances(systems, num_cameras, seed, xi, max_ray_angle_deg)
    cols = min(5, systems)
    rows = int(math.ceil(systems / cols))
    fig = _figure(3.2 * cols, 3.3 * rows + 0.6)
    cam_colors = ["tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:pink", "tab:olive", "tab:cyan"]
    for k, s in enumerate(inst):
        ax = fig.add_subplot(rows, cols, k + 1, projection="3d")
        X = s.point
        for i, cam in enumerate(s.trueCameras):
            color = cam_colors[i % len(cam_colors)]
            C = cam.center
            ax.plot(*zip(C, X), color=color, lw=0.6, ls="--", alpha=0.7)
            ax.scatter(*C, color=color, s=14, depthshade=False)
            _camera_glyph(ax, cam, 22.0, color)
        ax.scatter(*X, color="red", marker="*", s=90, depthshade=False, zorder=5)
        lim = 100.0
        ax.set_xlim(-lim, lim)
        ax.set_ylim(-lim, lim)
        ax.set_zlim(-lim, lim)
        ax.set_box_aspect((1, 1, 1))
        ax.set_title(f"system {k + 1}", fontsize=9)
        ax.tick_params(labelsize=6, pad=0)
    fig.suptitle(
        f"Synthetic protocol (Chesi TAC 2014 Sec. IV-A): {systems} systems, n = {num_cameras} cameras, "
        f"xi = {xi:g}, points and centres in a ball of radius 100 (seed {seed}); red star = scene point, "
        "dashed = rays", fontsize=9,
    )
    fig.subplots_adjust(left=0.01, right=0.99, bottom=0.02, top=0.90, wspace=0.05, hspace=0.12)
    return _save(fig, path)


def figure_image_projections(path: str, systems: int = 10, num_cameras: int = 4, seed: int = 2014, xi: float = 0.5,
                             max_ray_angle_deg: float = 90.0, image_noise: float = 1.0) -> str:
    """Fig. 1 (b): the image projections of each system's point in its n cameras (true pixels as
    dots, noisy pixels as crosses), the 1200 x 800 image of the protocol's K and the boundary of
    the visible region (rays max_ray_angle_deg off axis; for xi = 0.5 and 90 degrees the ellipse
    of normalized radius 1 / xi, i.e. the ellipse inscribed in the image)."""
    inst = _synthetic_instances(systems, num_cameras, seed, xi, max_ray_angle_deg, image_noise=image_noise)
    cols = min(5, systems)
    rows = int(math.ceil(systems / cols))
    fig = _figure(3.2 * cols, 2.45 * rows + 0.7)
    cam_colors = ["tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:pink", "tab:olive", "tab:cyan"]
    for k, s in enumerate(inst):
        ax = fig.add_subplot(rows, cols, k + 1)
        cam0 = s.trueCameras[0]
        boundary = visible_region_boundary(cam0, math.radians(max_ray_angle_deg))
        ax.plot(boundary[:, 0], boundary[:, 1], color="0.3", lw=1.0, label=f"{max_ray_angle_deg:g} deg boundary")
        K = cam0.K
        w, h = 2.0 * K[0, 2], 2.0 * K[1, 2]
        ax.plot([0, w, w, 0, 0], [0, 0, h, h, 0], color="0.7", lw=0.8, ls=":")
        for i in range(num_cameras):
            color = cam_colors[i % len(cam_colors)]
            u, v = s.trueImagePoints[i]
            ax.plot(u, v, "o", color=color, ms=4, label=f"camera {i + 1}" if k == 0 else None)
            un, vn = s.imagePoints[i]
            ax.plot(un, vn, "x", color=color, ms=5, mew=0.8)
        ax.set_xlim(-40, w + 40)
        ax.set_ylim(h + 40, -40)  # image convention: v down
        ax.set_aspect("equal")
        ax.set_title(f"system {k + 1}", fontsize=9)
        ax.tick_params(labelsize=6)
    fig.legend(*fig.axes[0].get_legend_handles_labels(), loc="lower center", ncol=num_cameras + 1, fontsize=8,
               frameon=False)
    fig.suptitle(
        f"Image projections: K = [300 0 600; 0 200 400; 0 0 1], xi = {xi:g}; solid: boundary of the visible "
        f"region (rays {max_ray_angle_deg:g} deg off axis, projected), dotted: 1200 x 800 image; "
        f"dots true pixels, crosses with noise eta_IN = {image_noise:g} px", fontsize=9,
    )
    fig.subplots_adjust(left=0.04, right=0.99, bottom=0.12, top=0.88, wspace=0.25, hspace=0.35)
    return _save(fig, path)


# ----------------------------------------------------------------------------- Fig. 2 (Wadham)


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
    """Hartley-normalized homogeneous n-view DLT (as samples/wadham.cpp)."""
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


def _corrupt(cam: ft.Camera, eta_ce: float, rotation_angles: bool, rng: np.random.Generator) -> ft.Camera:
    """The synthetic protocol's calibration error on one camera (factors uniform in 1 +- eta/100)."""

    def f() -> float:
        return 1.0 + eta_ce / 100.0 * (2.0 * rng.random() - 1.0)

    K = cam.K.copy()
    K[0, 0] *= f()
    K[1, 1] *= f()
    K[0, 2] *= f()
    K[1, 2] *= f()
    K[0, 1] *= f()
    xi = cam.xi * f()
    C = cam.center * np.array([f(), f(), f()])
    O = cam.R.T
    if not rotation_angles:
        O = _nearest_rotation(O * np.array([[f() for _ in range(3)] for _ in range(3)]))
        R = O.T
    else:
        r = ft.Camera(R=O).rvec * np.array([f(), f(), f()])
        R = ft.Camera(R=r).R.T
    return ft.Camera(K=K, D=cam.D, xi=xi, R=R, t=-(R @ C), imageSize=cam.imageSize)


@dataclass
class WadhamResult:
    truth: np.ndarray  # (P, 3) true points (DLT in the perspective cameras)
    p3d: np.ndarray  # (P, 3) VGG's reconstruction
    perspective: List[ft.Camera]
    generalized: List[ft.Camera]  # true generalized cameras
    estimates: Dict[str, np.ndarray] = field(default_factory=dict)  # method -> (P, 3)
    status: Dict[str, np.ndarray] = field(default_factory=dict)
    exact: Dict[str, np.ndarray] = field(default_factory=dict)
    errors: Dict[str, np.ndarray] = field(default_factory=dict)  # method -> (P,) 3-D error
    seconds: Dict[str, float] = field(default_factory=dict)
    protocol: str = "TAC"


def wadham_experiment(data_dir: str, methods: Sequence[str] = ("SDP", "LOCAL", "ALGEBRAIC"), protocol: str = "TAC",
                      shift: float = 0.25, xi: float = 0.5, seed: int = 2014, max_points: Optional[int] = None) -> WadhamResult:
    """The real-data protocol of samples/wadham.cpp in numpy: decomposed perspective cameras, DLT
    truth, generalized cameras (xi, centres moved by shift x median depth along the axis), the
    protocol's corruption (TAC: eta_IN = eta_CE = 0.2, rotation entries; MVA: eta = 1, rotation
    vector) drawn from numpy's generator (same distribution as the C++ sample, not the same
    draw), and triangulatePoints with each method on every view that sees a point."""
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
    eta_in, eta_ce, angles = (0.2, 0.2, False) if protocol == "TAC" else (1.0, 1.0, True)
    rng = np.random.default_rng(seed)
    corrupted = [_corrupt(g, eta_ce, angles, rng) for g in gen]
    px = true_px + rng.uniform(-eta_in, eta_in, size=true_px.shape)
    res = WadhamResult(truth=truth, p3d=p3d, perspective=cams, generalized=gen, protocol=protocol)
    for name in methods:
        code = int(getattr(ft, "METHOD_" + name))
        t0 = time.perf_counter()
        b = ft.triangulatePoints(corrupted, px, method=code)
        res.seconds[name] = time.perf_counter() - t0
        res.estimates[name] = np.asarray(b.points)
        res.status[name] = np.asarray(b.status)
        res.exact[name] = np.asarray(b.exact)
        res.errors[name] = np.linalg.norm(res.estimates[name] - truth, axis=1)
    return res


def _display_frame(cams: Sequence[ft.Camera]) -> np.ndarray:
    """Rows: the mean camera's right, forward (optical axis) and up (-y of the image) directions,
    orthonormalized: plotting in this frame shows the scene upright, as the cameras see it."""
    right = np.mean([c.R[0] for c in cams], axis=0)
    fwd = np.mean([c.R[2] for c in cams], axis=0)
    fwd /= np.linalg.norm(fwd)
    right -= fwd * (right @ fwd)
    right /= np.linalg.norm(right)
    up = np.cross(right, fwd)  # = -y: x cross z = -y
    return np.vstack([right, fwd, up])


def _box(pts: np.ndarray, lo_q: float = 0.005, hi_q: float = 0.995, margin: float = 0.08) -> Tuple[np.ndarray, float]:
    """Centre and half side of a cube holding the central quantiles of pts (robust to outliers)."""
    lo, hi = np.nanquantile(pts, lo_q, axis=0), np.nanquantile(pts, hi_q, axis=0)
    return (lo + hi) / 2, float(np.max(hi - lo)) / 2 * (1 + margin)


def _inside(pts: np.ndarray, mid: np.ndarray, half: float) -> np.ndarray:
    return np.all(np.isfinite(pts), axis=1) & np.all(np.abs(pts - mid) <= half, axis=1)


def _cube(ax: Any, mid: np.ndarray, half: float) -> None:
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_zlim(mid[2] - half, mid[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("right", fontsize=7, labelpad=-6)
    ax.set_ylabel("depth", fontsize=7, labelpad=-6)
    ax.set_zlabel("up", fontsize=7, labelpad=-6)
    ax.tick_params(labelsize=6, pad=-2)


def figure_wadham(path: str, result: WadhamResult) -> str:
    """Fig. 2: Wadham College, drawn in the mean camera's frame (right, depth, up). Left: VGG's
    p3d and the camera centres (perspective: black, generalized after the shift: red). Then, per
    method, the triangulated points coloured by their 3-D error (one colour scale for all). The
    box holds the central 99% of the points; the few outside it are counted, not drawn."""
    methods = list(result.estimates)
    cols = 1 + len(methods)
    fig = _figure(4.4 * cols + 0.8, 5.2)
    F = _display_frame(result.perspective)
    to = lambda X: np.asarray(X, dtype=float) @ F.T  # noqa: E731 - world -> display coordinates
    p3d = to(result.p3d)
    centres = to([c.center for c in result.perspective])
    gcentres = to([g.center for g in result.generalized])
    view = dict(elev=18.0, azim=-62.0)
    # Left panel: the scene and the cameras; the methods' panels: the scene's box only.
    mid_s, half_s = _box(np.vstack([p3d, centres, gcentres]), 0.0, 1.0, 0.05)
    keep = _inside(p3d, mid_s, half_s)
    ax = fig.add_subplot(1, cols, 1, projection="3d")
    ax.scatter(*p3d[keep].T, s=1.5, c="0.35", depthshade=False, label=f"VGG p3d ({len(p3d)} points)")
    for i in range(len(centres)):
        ax.plot(*zip(centres[i], gcentres[i]), color="red", lw=0.8)
    ax.scatter(*centres.T, color="black", s=18, depthshade=False, label="perspective centres")
    ax.scatter(*gcentres.T, color="red", s=18, depthshade=False, label="generalized centres (shifted)")
    _cube(ax, mid_s, half_s)
    ax.view_init(**view)
    ax.set_title("Wadham College, 5 views: scene and cameras", fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    mid, half = _box(p3d)
    all_err = np.concatenate([e[np.isfinite(e)] for e in result.errors.values()]) if methods else np.array([1.0])
    vmax = float(np.quantile(all_err, 0.98)) if all_err.size else 1.0
    sc = None
    for k, name in enumerate(methods):
        ax = fig.add_subplot(1, cols, k + 2, projection="3d")
        est, err = to(result.estimates[name]), result.errors[name]
        inside = _inside(est, mid, half)
        sc = ax.scatter(*est[inside].T, s=2.0, c=err[inside], cmap="viridis", vmin=0.0, vmax=vmax, depthshade=False)
        _cube(ax, mid, half)
        ax.view_init(**view)
        exact = result.exact[name]
        ok = result.status[name] == ft.STATUS_OK
        line2 = f"OK {100.0 * ok.mean():.1f}%" + (f", exact {100.0 * exact.mean():.1f}%" if name in ("SDP", "AUTO") else "")
        hidden = int(np.sum(np.all(np.isfinite(est), axis=1) & ~inside))
        ax.set_title(f"{name}: mean 3-D error {np.nanmean(err):.3f}\n{line2}; {hidden} points outside the box",
                     fontsize=9)
    if sc is not None:
        cax = fig.add_axes((0.93, 0.2, 0.012, 0.55))
        cb = fig.colorbar(sc, cax=cax)
        cb.set_label("3-D error (p3d units)", fontsize=8)
        cb.ax.tick_params(labelsize=7)
    fig.suptitle(
        f"Chesi TAC 2014 Sec. IV-B, {result.protocol} corruption: generalized cameras with the perspective K and "
        "orientation, xi = 0.5,\ncentres moved toward the scene by 0.25 x median depth; every point triangulated from "
        "all the views that see it (truth: perspective DLT)",
        fontsize=9,
    )
    fig.subplots_adjust(left=0.0, right=0.92, bottom=0.02, top=0.84, wspace=0.02)
    return _save(fig, path)


# ----------------------------------------------------------------------------- histograms


def synthetic_errors(methods: Sequence[str] = ("SDP", "LOCAL", "ALGEBRAIC"), count: int = 500, num_cameras: int = 4,
                     image_noise: float = 1.0, calibration_error: float = 1.0, seed: int = 2014) -> Dict[str, Dict[str, np.ndarray]]:
    """Per method: '3d' (||x - x_true||), 'reproj' (mean reprojection vs truth: true cameras,
    noise-free pixels), 'status', 'exact' over `count` systems of the synthetic protocol."""
    inst = _synthetic_instances(count, num_cameras, seed, 0.5, 90.0, image_noise, calibration_error)
    out: Dict[str, Dict[str, np.ndarray]] = {}
    for name in methods:
        code = int(getattr(ft, "METHOD_" + name))
        e3, rp, st, ex = [], [], [], []
        for s in inst:
            r = ft.triangulate(s.cameras, s.imagePoints, method=code)
            st.append(r.status)
            ex.append(r.exact)
            x = r.point
            if not np.all(np.isfinite(x)):
                e3.append(np.nan)
                rp.append(np.nan)
                continue
            e3.append(float(np.linalg.norm(x - s.point)))
            uv = np.vstack([ft.projectPoints(x[None], c) for c in s.trueCameras])
            rp.append(float(np.nanmean(np.linalg.norm(uv - s.trueImagePoints, axis=1))))
        out[name] = {"3d": np.array(e3), "reproj": np.array(rp), "status": np.array(st), "exact": np.array(ex)}
    return out


def figure_error_histograms(path: str, errors: Dict[str, Dict[str, np.ndarray]], title: str = "") -> str:
    """Histograms (log-spaced bins, outlines) of the 3-D and reprojection errors per method,
    with each method's mean and median in the legend. SDP (wide, light) and LOCAL (dashed) reach
    the same optimum on almost every system, so their outlines coincide."""
    fig = _figure(11.0, 4.2)
    for j, (key, label_x) in enumerate((("3d", "3-D error (scene units; points and centres in a ball of radius 100)"),
                                         ("reproj", "mean reprojection error vs truth (px)"))):
        ax = fig.add_subplot(1, 2, j + 1)
        vals = [v[key][np.isfinite(v[key]) & (v[key] > 0)] for v in errors.values()]
        allv = np.concatenate(vals) if vals else np.array([1.0])
        lo, hi = (np.quantile(allv, 0.001), allv.max()) if allv.size else (1e-3, 1.0)
        bins = np.logspace(math.log10(max(lo, 1e-12)), math.log10(max(hi, lo * 10)), 40)
        styles = {"SDP": dict(lw=3.2, alpha=0.45, ls="-"), "LOCAL": dict(lw=1.4, ls="--"), "ALGEBRAIC": dict(lw=1.4, ls="-")}
        for (name, v), data in zip(errors.items(), vals):
            color = METHOD_COLORS.get(name, None)
            label = f"{name}: mean {np.mean(data):.3g}, median {np.median(data):.3g}" if data.size else name
            if "exact" in v and np.any(v["exact"]):
                label += f", exact {100.0 * np.mean(v['exact']):.0f}%"
            ax.hist(data, bins=bins, histtype="step", color=color, label=label, **styles.get(name, dict(lw=1.4)))
        ax.set_xscale("log")
        from matplotlib.ticker import FixedLocator, LogLocator, NullFormatter, StrMethodFormatter

        # Labels at 1, 2, 5 x 10^k inside the data range (log axes otherwise label only 10^k).
        ticks = [m * 10.0**e for e in range(-12, 13) for m in (1, 2, 5) if bins[0] <= m * 10.0**e <= bins[-1]]
        ax.xaxis.set_major_locator(FixedLocator(ticks))
        ax.xaxis.set_major_formatter(StrMethodFormatter("{x:g}"))
        ax.xaxis.set_minor_locator(LogLocator(base=10.0, subs=tuple(range(2, 10))))
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set_xlabel(label_x)
        ax.set_ylabel("systems")
        ax.legend(fontsize=8, loc="upper left")
        ax.grid(alpha=0.3, which="both")
    if title:
        fig.suptitle(title + "\nSDP (wide) and LOCAL (dashed) find the same optimum, so their outlines coincide",
                     fontsize=10)
    fig.subplots_adjust(left=0.07, right=0.98, bottom=0.13, top=0.85, wspace=0.22)
    return _save(fig, path)
