"""fisheyetri: certified triangulation in generalized (unified-model / fisheye) cameras.

Python bindings of the C++ module cv::fisheyetri, with cv2-like conventions: the C++ names
(``triangulate``, ``triangulatePoints``, ``liftPoints``, ``projectPoints``, ``Camera``,
``makeSyntheticInstance``), UPPER_CASE constants, numpy arrays in and out, and
``fisheyetri.error`` (the C++ ``cv::Exception``) on misuse.

>>> import fisheyetri as ft
>>> inst = ft.makeSyntheticInstance(numCameras=3, seed=1)
>>> res = ft.triangulate(inst.cameras, inst.imagePoints)
>>> ft.statusToString(res.status)
'OK'
"""

from ._core import (
    LIFT_NOT_CONVERGED,
    LIFT_NOT_FINITE,
    LIFT_NOT_OBSERVED,
    LIFT_OK,
    LIFT_OUTSIDE_IMAGE,
    LIFT_OUTSIDE_MODEL,
    METHOD_ALGEBRAIC,
    METHOD_LOCAL,
    METHOD_SDP,
    METHOD_AUTO,
    setNumThreads,
    getNumThreads,
    ROTATION_ANGLES,
    ROTATION_ENTRIES_REORTHONORMALIZED,
    STATUS_BEHIND_CAMERA,
    STATUS_DEGENERATE,
    STATUS_NOT_CERTIFIED,
    STATUS_NOT_CONVERGED,
    STATUS_OK,
    STATUS_OUTSIDE_VALID_REGION,
    Camera,
    SyntheticInstance,
    TriangulationBatch,
    TriangulationResult,
    __version__,
    error,
    liftPoints,
    makeSyntheticInstance,
    methodToString,
    perturbCalibration,
    projectPoints,
    readBasaltCalibration,
    readKalibrCamchain,
    readKalibrCamera,
    readOmnidirCalibration,
    statusToString,
    triangulate,
    triangulatePoints,
    writeOmnidirCalibration,
)

__all__ = [
    "Camera",
    "LIFT_NOT_CONVERGED",
    "LIFT_NOT_FINITE",
    "LIFT_NOT_OBSERVED",
    "LIFT_OK",
    "LIFT_OUTSIDE_IMAGE",
    "LIFT_OUTSIDE_MODEL",
    "METHOD_ALGEBRAIC",
    "METHOD_LOCAL",
    "METHOD_SDP",
    "METHOD_AUTO",
    "setNumThreads",
    "getNumThreads",
    "ROTATION_ANGLES",
    "ROTATION_ENTRIES_REORTHONORMALIZED",
    "STATUS_BEHIND_CAMERA",
    "STATUS_DEGENERATE",
    "STATUS_NOT_CERTIFIED",
    "STATUS_NOT_CONVERGED",
    "STATUS_OK",
    "STATUS_OUTSIDE_VALID_REGION",
    "SyntheticInstance",
    "TriangulationBatch",
    "TriangulationResult",
    "__version__",
    "error",
    "liftPoints",
    "makeSyntheticInstance",
    "methodToString",
    "perturbCalibration",
    "projectPoints",
    "readBasaltCalibration",
    "readKalibrCamchain",
    "readKalibrCamera",
    "readOmnidirCalibration",
    "statusToString",
    "triangulate",
    "triangulatePoints",
    "writeOmnidirCalibration",
]

try:  # the SDP solver's report, present when the C++ library provides METHOD_SDP's SolverInfo
    from ._core import SolverInfo
except ImportError:  # pragma: no cover - depends on the C++ library's version
    pass
else:
    __all__.append("SolverInfo")
