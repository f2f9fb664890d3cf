# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Drawing helpers for generalized cameras (numpy only; the papers' figures are in
``samples/python/paper_figures.py``).

- :func:`visible_region_boundary`: the pixels where a camera images the rays at a given angle from
  its optical axis, e.g. the boundary of a 180-degree field of view.
"""

from __future__ import annotations

import math

import numpy as np

import fisheyetri as ft

__all__ = ["visible_region_boundary"]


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
