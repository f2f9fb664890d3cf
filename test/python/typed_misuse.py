# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Wrong uses that the stubs must reject: `mypy` must report an error on each marked line."""

import numpy as np

import fisheyetri as ft

cam = ft.Camera(K=np.eye(3))
ft.triangulate(cam, np.zeros((2, 2)))  # E: a Camera is not a sequence of cameras
ft.triangulate([cam, cam], np.zeros((2, 2)), method="LOCAL")  # E: method is an int
ft.projectPoints(np.zeros((1, 3)), np.eye(3))  # E: camera must be a Camera
x: int = ft.triangulate([cam, cam], np.zeros((2, 2))).point  # E: point is an array
ft.makeSyntheticInstance(4)  # E: keyword-only
cam.xi = 2.0  # E: read-only property
