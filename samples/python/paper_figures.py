# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Pictures of the papers' experiments (matplotlib, PNG through the Agg canvas; no pyplot state).

- :func:`figure_synthetic_systems` and :func:`figure_image_projections`: Fig. 1 of Chesi (TAC 2014,
  MVA 2013): cameras and scene points in 3-D for a few synthetic vision systems, and their image
  projections with the boundary of each camera's visible region (rays at the field-of-view limit,
  projected through the unified model: :func:`fisheyetri.plots.visible_region_boundary`).
- :func:`figure_wadham`: Fig. 2: the Wadham College points (VGG's ``p3d``) and the points
  triangulated in the generalized cameras of the real-data protocol (:mod:`wadham_protocol`).
- :func:`synthetic_errors` and :func:`figure_error_histograms`: 3-D and reprojection error
  histograms per method on the synthetic protocol.

Needs matplotlib (``pip install '.[plots]'``).
"""

from __future__ import annotations

import math
import os
from typing import Any, Dict, List, Sequence, Tuple

import numpy as np

import fisheyetri as ft
from fisheyetri.plots import visible_region_boundary
from sample_util import method_code
from wadham_protocol import WadhamResult

__all__ = [
    "figure_synthetic_systems",
    "figure_image_projections",
    "figure_wadham",
    "synthetic_errors",
    "figure_error_histograms",
    "METHOD_COLORS",
    "PAPER_K",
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


def synthetic_errors(methods: Sequence[str] = ("SDP", "LOCAL", "ALGEBRAIC", "AUTO"), count: int = 500, num_cameras: int = 4,
                     image_noise: float = 1.0, calibration_error: float = 1.0, seed: int = 2014) -> Dict[str, Dict[str, np.ndarray]]:
    """Per method: '3d' (||x - x_true||), 'reproj' (mean reprojection vs truth: true cameras,
    noise-free pixels), 'status', 'exact' over `count` systems of the synthetic protocol."""
    inst = _synthetic_instances(count, num_cameras, seed, 0.5, 90.0, image_noise, calibration_error)
    out: Dict[str, Dict[str, np.ndarray]] = {}
    for name in methods:
        code = method_code(name)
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
    with each method's mean and median in the legend. SDP (wide, light), LOCAL (dashed) and AUTO
    (dotted) reach the same optimum on almost every system, so their outlines coincide."""
    fig = _figure(11.0, 4.2)
    for j, (key, label_x) in enumerate((("3d", "3-D error (scene units; points and centres in a ball of radius 100)"),
                                         ("reproj", "mean reprojection error vs truth (px)"))):
        ax = fig.add_subplot(1, 2, j + 1)
        vals = [v[key][np.isfinite(v[key]) & (v[key] > 0)] for v in errors.values()]
        allv = np.concatenate(vals) if vals else np.array([1.0])
        lo, hi = (np.quantile(allv, 0.001), allv.max()) if allv.size else (1e-3, 1.0)
        bins = np.logspace(math.log10(max(lo, 1e-12)), math.log10(max(hi, lo * 10)), 40)
        styles = {"SDP": dict(lw=3.2, alpha=0.45, ls="-"), "LOCAL": dict(lw=1.4, ls="--"), "ALGEBRAIC": dict(lw=1.4, ls="-"),
                  "AUTO": dict(lw=1.4, ls=":")}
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
        fig.suptitle(title + "\nSDP (wide), LOCAL (dashed) and AUTO (dotted) find the same optimum, so their outlines coincide",
                     fontsize=10)
    fig.subplots_adjust(left=0.07, right=0.98, bottom=0.13, top=0.85, wspace=0.22)
    return _save(fig, path)
