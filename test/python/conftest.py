"""Shared fixtures of the Python binding tests."""

import numpy as np
import pytest

import fisheyetri as ft


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20140707)


@pytest.fixture
def fisheye() -> ft.Camera:
    """A camera with distortion, skew, xi > 1 (FOV beyond 180 degrees) and a general pose."""
    K = np.array([[310.0, 1.5, 640.0], [0.0, 305.0, 480.0], [0.0, 0.0, 1.0]])
    return ft.Camera(K=K, D=[-0.05, 0.01, 0.001, -0.002], xi=1.3, R=[0.1, -0.2, 0.3], t=[1.0, 2.0, -0.5])
