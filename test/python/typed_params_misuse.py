# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Wrong uses of TriangulationParams that the stubs must reject: mypy reports an error on each marked line."""

import numpy as np

import fisheyetri as ft

ft.TriangulationParams(ft.METHOD_SDP)  # E: keyword-only
ft.TriangulationParams(method="SDP")  # E: method is an int
p = ft.TriangulationParams()
p.sdpTolerance = "tight"  # E: a float field
ft.triangulateRays(np.zeros((2, 3)), np.eye(2, 3), params={"method": 1})  # E: params is a TriangulationParams
ft.triangulateRays(np.zeros((2, 3)), np.eye(2, 3), mehtod=1)  # E: unknown keyword
