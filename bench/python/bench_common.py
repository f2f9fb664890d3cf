# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Helpers shared by the Python benchmarks (run as scripts from this folder: `import bench_common`):
the CPU-time clock of a repeated body, and the bearing-frame rotations pycolmap's refinement uses."""

from __future__ import annotations

import time
from typing import Callable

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
