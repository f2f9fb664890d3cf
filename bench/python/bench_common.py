# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Helpers shared by the Python benchmarks (run as scripts from this folder: `import bench_common`):
the CPU-time clock of a repeated body, the bearing-frame rotations pycolmap's refinement uses, and
pycolmap's side of a COLMAP model for estimate_triangulation (model_compare.py, bench_retriangulate.py)."""

from __future__ import annotations

import math
import time
from typing import Any, Callable, List, NamedTuple

import numpy as np


def cpu_seconds_per_item(body: Callable[[], object], count: int, min_seconds: float) -> float:
    """CPU seconds per item of body() (which handles `count` items: tracks, points), repeated until
    min_seconds of CPU time have passed (at least once)."""
    calls = 0
    t0 = time.process_time()
    while True:
        body()
        calls += count
        elapsed = time.process_time() - t0
        if elapsed >= min_seconds:
            return elapsed / calls


def bearing_axis_rotations(bearings: np.ndarray) -> np.ndarray:
    """Rotations Q (..., 3, 3) with Q w = e_z for unit bearings w (..., 3): rows a, b, w with
    a = normalize(h x w) for a helper axis h not near w, b = w x a (so a x b = w)."""
    helper = np.where(np.abs(bearings[..., :1]) < 0.9, [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    a = np.cross(helper, bearings)
    a /= np.linalg.norm(a, axis=-1, keepdims=True)
    b = np.cross(bearings, a)
    return np.stack([a, b, bearings], axis=-2)


class PycolmapInputs(NamedTuple):
    """pycolmap's inputs for estimate_triangulation on a COLMAP model, per image row of the model
    (fisheyetri.colmap_model's image order: model.image_ids)."""

    reconstruction: Any  # pycolmap.Reconstruction read from the model's folder
    cams_from_world: List[Any]  # Rigid3d per image row
    cameras: List[Any]  # pycolmap.Camera per image row
    options: Any  # EstimateTriangulationOptions: ANGULAR_ERROR residual, ransac.max_error in radians


def pycolmap_inputs(model_dir: str, model: Any, max_error_deg: float) -> PycolmapInputs:
    """The reconstruction in model_dir read by pycolmap (binary or text, as `model` was read), each
    image row's cam_from_world and camera, and the options of a run at max_error_deg degrees of
    angular error: what bench_retriangulate.py --colmap-model and model_compare.py hand to
    pycolmap.estimate_triangulation."""
    import pycolmap

    rb = pycolmap.Reconstruction()
    rb.read_binary(model_dir) if model.format == "binary" else rb.read_text(model_dir)
    ids = model.image_ids.tolist()
    opts = pycolmap.EstimateTriangulationOptions()
    opts.ransac.max_error = math.radians(max_error_deg)
    opts.residual_type = pycolmap.TriangulationResidualType.ANGULAR_ERROR
    return PycolmapInputs(rb, [rb.images[i].cam_from_world() for i in ids], [rb.cameras[rb.images[i].camera_id] for i in ids], opts)


def camera_bearings(cameras: List[Any], image_index: np.ndarray, uv: np.ndarray):
    """((M, 3) unit rays in the camera frame of each pixel, NaN where liftPoints does not give
    LIFT_OK; (M,) bool the LIFT_OK rows), one liftPoints call per image (the retriangulation lifts in
    C++ since session 12; the benches that inspect its choices lift here)."""
    import fisheyetri as ft
    from fisheyetri import retriangulate as rt

    g = rt._ImageGroups(np.asarray(image_index))
    uv_s = np.take(np.asarray(uv, dtype=np.float64), g.order, axis=0)
    b_s = np.full((len(g.order), 3), np.nan)
    ok_s = np.zeros(len(g.order), dtype=bool)
    for a, b, im in zip(g.starts.tolist(), g.ends.tolist(), g.images.tolist()):
        bb, st = ft.liftPoints(uv_s[a:b], cameras[im], return_status=True)
        ok_s[a:b] = st == int(ft.LIFT_OK)
        b_s[a:b] = np.where(ok_s[a:b, None], bb, np.nan)
    b_s[ok_s] /= np.linalg.norm(b_s[ok_s], axis=1, keepdims=True)
    bearings, ok = np.empty_like(b_s), np.empty_like(ok_s)
    bearings[g.order], ok[g.order] = b_s, ok_s
    return bearings, ok
