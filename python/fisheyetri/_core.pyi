"""Type stubs of fisheyetri._core (the pybind11 extension); checked by mypy in the test suite."""

from typing import Final, Iterator, Literal, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

_Array = npt.ArrayLike
_F64 = npt.NDArray[np.float64]
_I32 = npt.NDArray[np.int32]
_Bool = npt.NDArray[np.bool_]

__version__: Final[str]

LIFT_OK: Final[int]
LIFT_OUTSIDE_MODEL: Final[int]
LIFT_NOT_CONVERGED: Final[int]
LIFT_OUTSIDE_IMAGE: Final[int]
LIFT_NOT_FINITE: Final[int]

METHOD_ALGEBRAIC: Final[int]
METHOD_LOCAL: Final[int]
METHOD_SDP: Final[int]

STATUS_OK: Final[int]
STATUS_DEGENERATE: Final[int]
STATUS_BEHIND_CAMERA: Final[int]
STATUS_OUTSIDE_VALID_REGION: Final[int]
STATUS_NOT_CERTIFIED: Final[int]
STATUS_NOT_CONVERGED: Final[int]

ROTATION_ENTRIES_REORTHONORMALIZED: Final[int]
ROTATION_ANGLES: Final[int]

class error(Exception):
    """The C++ cv::Exception: str(e) is e.what(); e.err the message naming the argument."""

    code: int
    err: str
    func: str
    file: str
    line: int
    msg: str

class Camera:
    def __init__(
        self,
        K: _Array | None = None,
        D: _Array | None = None,
        xi: float = 0.0,
        R: _Array | None = None,
        t: _Array | None = None,
        imageSize: Tuple[int, int] | None = None,
    ) -> None: ...
    @property
    def K(self) -> _F64: ...
    @property
    def D(self) -> _F64: ...
    @property
    def xi(self) -> float: ...
    @property
    def R(self) -> _F64: ...
    @property
    def t(self) -> _F64: ...
    @property
    def rvec(self) -> _F64: ...
    @property
    def center(self) -> _F64: ...
    @property
    def imageSize(self) -> Tuple[int, int]: ...
    def maxRayAngle(self) -> float: ...
    def __eq__(self, other: object) -> bool: ...
    def __ne__(self, other: object) -> bool: ...
    def __getstate__(self) -> tuple: ...  # type: ignore[type-arg]
    def __setstate__(self, state: tuple) -> None: ...  # type: ignore[type-arg]
    __hash__: None  # type: ignore[assignment]

class TriangulationResult:
    @property
    def point(self) -> _F64: ...
    @property
    def status(self) -> int: ...
    @property
    def method(self) -> int: ...
    @property
    def cost(self) -> float: ...
    @property
    def residual(self) -> float: ...
    @property
    def bound(self) -> float: ...
    @property
    def residualLowerBound(self) -> float: ...
    @property
    def gap(self) -> float: ...
    @property
    def exact(self) -> bool: ...
    @property
    def iterations(self) -> int: ...
    @property
    def angularErrors(self) -> _F64: ...
    @property
    def reprojectionErrors(self) -> _F64: ...
    @property
    def viewStatus(self) -> _I32: ...
    def __getstate__(self) -> tuple: ...  # type: ignore[type-arg]
    def __setstate__(self, state: tuple) -> None: ...  # type: ignore[type-arg]

class TriangulationBatch:
    @property
    def points(self) -> _F64: ...
    @property
    def status(self) -> _I32: ...
    @property
    def method(self) -> _I32: ...
    @property
    def iterations(self) -> _I32: ...
    @property
    def cost(self) -> _F64: ...
    @property
    def residual(self) -> _F64: ...
    @property
    def bound(self) -> _F64: ...
    @property
    def residualLowerBound(self) -> _F64: ...
    @property
    def gap(self) -> _F64: ...
    @property
    def exact(self) -> _Bool: ...
    @property
    def angularErrors(self) -> _F64: ...
    @property
    def reprojectionErrors(self) -> _F64: ...
    @property
    def viewStatus(self) -> _I32: ...
    @property
    def results(self) -> list[TriangulationResult]: ...
    def __len__(self) -> int: ...
    def __getitem__(self, index: int) -> TriangulationResult: ...
    def __iter__(self) -> Iterator[TriangulationResult]: ...
    def __getstate__(self) -> tuple: ...  # type: ignore[type-arg]
    def __setstate__(self, state: tuple) -> None: ...  # type: ignore[type-arg]

class SyntheticInstance:
    @property
    def point(self) -> _F64: ...
    @property
    def cameras(self) -> list[Camera]: ...
    @property
    def trueCameras(self) -> list[Camera]: ...
    @property
    def imagePoints(self) -> _F64: ...
    @property
    def trueImagePoints(self) -> _F64: ...
    def __getstate__(self) -> tuple: ...  # type: ignore[type-arg]
    def __setstate__(self, state: tuple) -> None: ...  # type: ignore[type-arg]

def statusToString(status: int) -> str: ...
def methodToString(method: int) -> str: ...
@overload
def projectPoints(objectPoints: _Array, camera: Camera, return_status: Literal[False] = False) -> _F64: ...
@overload
def projectPoints(objectPoints: _Array, camera: Camera, return_status: Literal[True]) -> Tuple[_F64, _I32]: ...
@overload
def projectPoints(objectPoints: _Array, camera: Camera, return_status: bool) -> Union[_F64, Tuple[_F64, _I32]]: ...
@overload
def liftPoints(imagePoints: _Array, camera: Camera, return_status: Literal[False] = False) -> _F64: ...
@overload
def liftPoints(imagePoints: _Array, camera: Camera, return_status: Literal[True]) -> Tuple[_F64, _I32]: ...
@overload
def liftPoints(imagePoints: _Array, camera: Camera, return_status: bool) -> Union[_F64, Tuple[_F64, _I32]]: ...
def triangulate(
    cameras: Sequence[Camera],
    imagePoints: _Array,
    *,
    method: int = ...,
    minDistanceRel: float = ...,
    maxDistanceRel: float = ...,
    degenerateTol: float = ...,
    localXtolRel: float = ...,
    localMaxIterations: int = ...,
) -> TriangulationResult: ...
def triangulatePoints(
    cameras: Sequence[Camera],
    imagePoints: _Array,
    *,
    method: int = ...,
    minDistanceRel: float = ...,
    maxDistanceRel: float = ...,
    degenerateTol: float = ...,
    localXtolRel: float = ...,
    localMaxIterations: int = ...,
) -> TriangulationBatch: ...
def makeSyntheticInstance(
    *,
    numCameras: int = 4,
    imageNoise: float = 0.0,
    calibrationError: float = 0.0,
    outlier: bool = False,
    outlierNoise: float = 100.0,
    sceneRadius: float = 100.0,
    xi: float = 0.5,
    K: _Array | None = None,
    maxRayAngleDeg: float = 90.0,
    rotationPerturbation: int = ...,
    seed: int = 2014,
    index: int = 0,
) -> SyntheticInstance: ...
