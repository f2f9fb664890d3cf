# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""A small typed use of the package: `mypy --strict` must accept it (see test_bindings.py)."""

from typing import Tuple

import numpy as np
import numpy.typing as npt
from typing_extensions import assert_type

import fisheyetri as ft

F64 = npt.NDArray[np.float64]
I32 = npt.NDArray[np.int32]


def main() -> None:
    inst: ft.SyntheticInstance = ft.makeSyntheticInstance(numCameras=4, imageNoise=1.0, seed=2014, index=0)
    cams: list[ft.Camera] = inst.cameras
    res = ft.triangulate(cams, inst.imagePoints, method=ft.METHOD_LOCAL, localMaxIterations=100)
    assert_type(res, ft.TriangulationResult)
    assert_type(res.point, F64)
    assert_type(res.status, int)
    assert_type(res.exact, bool)
    assert_type(res.viewStatus, I32)
    name: str = ft.statusToString(res.status) + ft.methodToString(res.method)
    uv = ft.projectPoints(np.zeros((2, 3)), cams[0])
    assert_type(uv, F64)
    both = ft.projectPoints(np.zeros((2, 3)), cams[0], return_status=True)
    assert_type(both, Tuple[F64, I32])
    b, st = ft.liftPoints(uv, cams[0], return_status=True)
    assert_type(b, F64)
    tracks = np.stack([inst.imagePoints, inst.imagePoints])
    batch = ft.triangulatePoints(cams, tracks, method=ft.METHOD_ALGEBRAIC)
    assert_type(batch.points, F64)
    assert_type(batch.exact, npt.NDArray[np.bool_])
    first: ft.TriangulationResult = batch[0]
    for r in batch:
        assert_type(r, ft.TriangulationResult)
    cam = ft.Camera(K=np.eye(3), D=None, xi=0.5, R=np.eye(3), t=[0.0, 0.0, 1.0], imageSize=(640, 480))
    w, h = cam.imageSize
    angle: float = cam.maxRayAngle()
    try:
        ft.Camera(xi=-1.0)
    except ft.error as e:
        message: str = e.err
        code: int = e.code
        print(message, code)
    version: str = ft.__version__
    print(name, st, first, w, h, angle, version, len(batch))


if __name__ == "__main__":
    main()
