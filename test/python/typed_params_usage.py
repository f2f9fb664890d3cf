# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Typed use of TriangulationParams and triangulateRays: `mypy --strict` must accept it."""

import numpy as np
from typing_extensions import assert_type

import fisheyetri as ft


def main() -> None:
    params = ft.TriangulationParams(method=ft.METHOD_SDP, sdpTolerance=1e-6)
    params.sdpSparse = True
    params.check()
    assert_type(params.localMaxIterations, int)
    inst = ft.makeSyntheticInstance(numCameras=3)
    res = ft.triangulate(inst.cameras, inst.imagePoints, params=params, method=ft.METHOD_AUTO)
    rays = ft.triangulateRays(np.zeros((2, 3)), np.eye(2, 3), params=params)
    assert_type(rays, ft.TriangulationResult)
    info: ft.SolverInfo = res.solver
    batch = ft.triangulatePoints(inst.cameras, inst.imagePoints[None], params=None)
    print(info.statusName, batch.certifiedBy, params == ft.TriangulationParams())


if __name__ == "__main__":
    main()
