# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Readers and writers around triangulatePoints(): observations CSV in, PLY / CSV / COLMAP out.

Everything here is plain Python (numpy and the standard library). The writers never leave a
partial file behind: :class:`AtomicOutputs` writes each output to a temporary file in the target
directory and renames all of them into place only when every one was written (``os.replace``).

Observations CSV::

    point_id,camera_id,u,v
    0,0,612.25,401.5
    0,1,598.0,388.75

``point_id`` is any label (kept as text, output in order of first appearance), ``camera_id`` the
index of the camera in the rig (0-based), ``u, v`` the pixel. Extra columns are ignored.
"""

from __future__ import annotations

import csv
import math
import os
import tempfile
from dataclasses import dataclass, field
from typing import IO, Any, Dict, Iterator, List, Optional, Sequence, TextIO, Tuple

import numpy as np

__all__ = [
    "OBSERVATION_COLUMNS",
    "InputError",
    "Observations",
    "read_observations",
    "ObservationList",
    "read_observation_list",
    "write_observations",
    "AtomicOutputs",
    "write_ply",
    "write_points_csv",
    "write_colmap_points3d",
    "write_colmap_points3d_rows",
    "per_point_table",
    "per_point_table_rows",
    "read_ply",
    "POINT_CSV_COLUMNS",
]

OBSERVATION_COLUMNS = ("point_id", "camera_id", "u", "v")


class InputError(ValueError):
    """Bad user input (a file that is missing or malformed); the message is one line."""


@dataclass
class Observations:
    """Tracks as the (P, V, 2) NaN-padded array triangulatePoints() takes.

    point_ids: the P labels in order of first appearance; tracks: (P, V, 2) float64 with NaN where
    camera v does not see point p; rows: for every (p, v) seen, the 0-based index of that
    observation among camera v's observations in file order (COLMAP's POINT2D_IDX), else -1.
    """

    point_ids: List[str]
    tracks: np.ndarray
    point2d_index: np.ndarray
    num_observations: int = 0
    per_camera: List[int] = field(default_factory=list)


def _line_error(path: str, line: int, what: str) -> InputError:
    return InputError(f"{path}:{line}: {what}")


@dataclass
class ObservationList:
    """Observations as rows, the long format triangulateObservations() takes.

    point_ids: the P labels in order of first appearance; point_index (M,) int64: each row's index
    into point_ids; camera_index (M,) int32; uv (M, 2) float64 (finite); point2d_index (M,) int64:
    the row's index among its camera's rows in file order (COLMAP's POINT2D_IDX); per_camera: the
    row count of every camera. Rows are in file order.
    """

    point_ids: List[str]
    point_index: np.ndarray
    camera_index: np.ndarray
    uv: np.ndarray
    point2d_index: np.ndarray
    per_camera: List[int] = field(default_factory=list)

    @property
    def num_observations(self) -> int:
        return int(self.point_index.shape[0])


def _check_file(path: str) -> None:
    if not os.path.isfile(path):
        raise InputError(f"{path}: no such file" if not os.path.exists(path) else f"{path}: not a regular file")


def _read_header(path: str) -> Tuple[List[str], List[int]]:
    """The header's fields and the columns of point_id, camera_id, u, v; InputError naming line 1."""
    try:
        f = open(path, newline="", encoding="utf-8-sig")
    except OSError as e:
        raise InputError(f"{path}: cannot open: {e.strerror}") from None
    with f:
        try:
            header = next(csv.reader(f))
        except StopIteration:
            raise InputError(f"{path}: empty file; expected the header {','.join(OBSERVATION_COLUMNS)}") from None
        except (csv.Error, UnicodeDecodeError) as e:
            raise InputError(f"{path}:1: not a CSV file ({e})") from None
    names = [h.strip().lower() for h in header]
    missing = [c for c in OBSERVATION_COLUMNS if c not in names]
    if missing:
        raise InputError(
            f"{path}:1: bad header {','.join(h.strip() for h in header)!r}: expected columns "
            f"{','.join(OBSERVATION_COLUMNS)} (missing {', '.join(missing)})"
        )
    return header, [names.index(c) for c in OBSERVATION_COLUMNS]


def _point2d_index(cams: np.ndarray, num_cameras: int) -> Tuple[np.ndarray, List[int]]:
    """Each row's index among its camera's rows in file order, and the rows per camera."""
    counts = np.bincount(cams, minlength=num_cameras)
    order = np.argsort(cams, kind="stable")
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    out = np.empty(len(cams), dtype=np.int64)
    out[order] = np.arange(len(cams)) - np.repeat(starts, counts)
    return out, [int(c) for c in counts]


def read_observation_list(path: str, num_cameras: int, engine: str = "auto") -> ObservationList:
    """Reads an observations CSV (header ``point_id,camera_id,u,v``) for a rig of num_cameras as rows.

    The file is read vectorized in bounded chunks straight into the final arrays (see
    :mod:`fisheyetri.observation_readers`): by pyarrow's CSV reader when pyarrow is installed,
    else by numpy.loadtxt; engine "pyarrow", "numpy" or "python" forces one. A file that
    fails any check, or that only Python's csv module reads (quoting, padding, short rows), is
    re-read row by row, which raises InputError with one line naming the file and line: a missing
    file, a bad header, a row with missing or non-numeric fields, an empty point_id, a camera id
    outside [0, num_cameras), a non-finite pixel, the same (point_id, camera_id) twice, no
    observations.
    """
    if engine not in ("auto", "pyarrow", "numpy", "python"):
        raise ValueError(f"engine must be 'auto', 'pyarrow', 'numpy' or 'python', not {engine!r}")
    _check_file(path)
    header, col = _read_header(path)
    use = engine
    if engine == "auto":
        try:
            import pyarrow.csv  # noqa: F401

            use = "pyarrow"
        except ImportError:
            use = "numpy"
    if use != "python":
        obs = _read_vectorized(use, path, header, col, num_cameras)
        if obs is not None:
            return obs
    return _scan_observations(path, num_cameras, header, col)


def _read_vectorized(use: str, path: str, header: List[str], col: List[int], num_cameras: int) -> Optional[ObservationList]:
    """The ObservationList by the pyarrow or numpy chunked reader; None when that reader refuses
    the file (its arrays are gone on return, before the row-by-row scan)."""
    from . import observation_readers as readers

    try:
        if use == "pyarrow":
            sink = readers.read_pyarrow(path, header, col, num_cameras)
        else:
            sink = readers.read_numpy(path, col, num_cameras)
        labels, index, cams, uv, p2d, per_camera = sink.finish()
    except ImportError:
        raise
    except Exception:  # noqa: BLE001 - anything unusual: the row-by-row scan says what
        return None
    return ObservationList(labels, index, cams, uv, p2d, per_camera)


def _scan_observations(path: str, num_cameras: int, header: List[str], col: List[int]) -> ObservationList:
    """Row by row with Python's csv module: every check, the first failure an InputError naming its line."""
    try:
        f = open(path, newline="", encoding="utf-8-sig")
    except OSError as e:
        raise InputError(f"{path}: cannot open: {e.strerror}") from None
    index_of: Dict[str, int] = {}
    labels: List[str] = []
    pts: List[int] = []
    cams: List[int] = []
    us: List[float] = []
    vs: List[float] = []
    seen: set[Tuple[int, int]] = set()
    need = max(col) + 1
    with f:
        reader = csv.reader(f)
        try:
            next(reader)
            for row in reader:
                line = reader.line_num
                if not row or all(not x.strip() for x in row):
                    continue
                if len(row) < need:
                    raise _line_error(path, line, f"expected {len(header)} fields, got {len(row)}")
                label = row[col[0]].strip()
                if not label:
                    raise _line_error(path, line, "empty point_id")
                cam_text = row[col[1]].strip()
                try:
                    cam = int(cam_text)
                except ValueError:
                    raise _line_error(path, line, f"camera_id {cam_text!r} is not an integer") from None
                if not 0 <= cam < num_cameras:
                    raise _line_error(
                        path, line, f"unknown camera id {cam} (the rig has {num_cameras} cameras: ids 0..{num_cameras - 1})"
                    )
                try:
                    u = float(row[col[2]])
                    v = float(row[col[3]])
                except ValueError:
                    raise _line_error(path, line, f"pixel ({row[col[2]].strip()!r}, {row[col[3]].strip()!r}) is not numeric") from None
                if not (math.isfinite(u) and math.isfinite(v)):
                    raise _line_error(path, line, f"pixel ({u}, {v}) is not finite")
                p = index_of.get(label)
                if p is None:
                    p = index_of[label] = len(labels)
                    labels.append(label)
                if (p, cam) in seen:
                    raise _line_error(path, line, f"point {label!r} observed twice by camera {cam}")
                seen.add((p, cam))
                pts.append(p)
                cams.append(cam)
                us.append(u)
                vs.append(v)
        except (csv.Error, UnicodeDecodeError) as e:
            raise InputError(f"{path}:{reader.line_num}: not a valid CSV row ({e})") from None
    if not pts:
        raise InputError(f"{path}: no observations after the header")
    cams32 = np.asarray(cams, dtype=np.int32)
    p2d, per_camera = _point2d_index(cams32, num_cameras)
    return ObservationList(labels, np.asarray(pts, dtype=np.int64), cams32, np.column_stack([us, vs]).astype(np.float64),
                           p2d, per_camera)


def read_observations(path: str, num_cameras: int) -> Observations:
    """Reads an observations CSV as the dense (P, V, 2) tracks (see read_observation_list for the
    checks; the same InputError messages). Memory P x V: for large rigs use read_observation_list."""
    obs = read_observation_list(path, num_cameras)
    P = len(obs.point_ids)
    tracks = np.full((P, num_cameras, 2), np.nan)
    point2d = np.full((P, num_cameras), -1, dtype=np.int64)
    tracks[obs.point_index, obs.camera_index] = obs.uv
    point2d[obs.point_index, obs.camera_index] = obs.point2d_index
    return Observations(obs.point_ids, tracks, point2d, obs.num_observations, obs.per_camera)


def write_observations(f: TextIO, tracks: np.ndarray, point_ids: Optional[Sequence[Any]] = None) -> int:
    """Writes a (P, V, 2) NaN-padded array as an observations CSV; returns the rows written."""
    tracks = np.asarray(tracks, dtype=float)
    w = csv.writer(f, lineterminator="\n")
    w.writerow(OBSERVATION_COLUMNS)
    n = 0
    for p in range(tracks.shape[0]):
        label = p if point_ids is None else point_ids[p]
        for v in range(tracks.shape[1]):
            u, vv = tracks[p, v]
            if np.isfinite(u) and np.isfinite(vv):
                w.writerow([label, v, repr(float(u)), repr(float(vv))])
                n += 1
    return n


class AtomicOutputs:
    """Several output files written all-or-nothing.

    ``open(path)`` returns a text file that is a temporary in path's directory; ``commit()``
    renames every temporary to its target (os.replace); leaving the ``with`` block by an exception
    (or calling ``discard()``) removes every temporary, so no partial output is ever left behind.
    """

    def __init__(self) -> None:
        self._files: List[Tuple[IO[str], str, str]] = []
        self._done = False

    @staticmethod
    def check_target(path: str) -> None:
        """Raises InputError when path cannot be an output file (a directory, no such folder)."""
        folder = os.path.dirname(os.path.abspath(path))
        if os.path.isdir(path):
            raise InputError(f"{path}: is a directory; give an output file name")
        if not os.path.isdir(folder):
            raise InputError(f"{path}: output folder {folder} does not exist")
        if not os.access(folder, os.W_OK):
            raise InputError(f"{path}: output folder {folder} is not writable")

    def open(self, path: str) -> TextIO:
        self.check_target(path)
        folder = os.path.dirname(os.path.abspath(path))
        fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=".tmp", dir=folder)
        f = os.fdopen(fd, "w", newline="", encoding="utf-8")
        self._files.append((f, tmp, path))
        return f

    def commit(self) -> None:
        for f, _, _ in self._files:
            f.flush()
            os.fsync(f.fileno())
            f.close()
        for _, tmp, path in self._files:
            # mkstemp creates 0600 files; give the outputs the usual permissions (umask applied).
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(tmp, 0o666 & ~umask)
            os.replace(tmp, path)
        self._done = True

    def discard(self) -> None:
        for f, tmp, _ in self._files:
            try:
                f.close()
            finally:
                if os.path.exists(tmp):
                    os.unlink(tmp)
        self._files = []

    def __enter__(self) -> "AtomicOutputs":
        return self

    def __exit__(self, exc_type: Any, exc: Any, tb: Any) -> None:
        if not self._done:
            self.discard()


def _num(x: float) -> str:
    """Shortest round-trip text of a float ('nan', 'inf' as such)."""
    return repr(float(x)) if math.isfinite(x) else ("nan" if math.isnan(x) else ("inf" if x > 0 else "-inf"))


def _mean_finite(a: np.ndarray) -> np.ndarray:
    """Row means over the finite entries (NaN where a row has none), without warnings."""
    a = np.asarray(a, dtype=float)
    ok = np.isfinite(a)
    n = ok.sum(axis=1)
    s = np.where(ok, a, 0.0).sum(axis=1)
    out = np.full(a.shape[0], np.nan)
    np.divide(s, n, out=out, where=n > 0)
    return out


def _max_finite(a: np.ndarray) -> np.ndarray:
    a = np.asarray(a, dtype=float)
    ok = np.isfinite(a)
    out = np.where(ok, a, -np.inf).max(axis=1, initial=-np.inf)
    return np.where(ok.any(axis=1), out, np.nan)


def _table(batch: Any, method: np.ndarray, views: np.ndarray, reprojection: Tuple[np.ndarray, np.ndarray],
           angular: Tuple[np.ndarray, np.ndarray]) -> Dict[str, np.ndarray]:
    """The writers' per-point table: the legacy keys, then every other per-point column of the
    record (fisheyetri.record) by its column name."""
    from . import record

    table = {
        "points": np.asarray(batch.points, dtype=float),
        "status": np.asarray(batch.status, dtype=np.int64),
        "method": method,
        "exact": np.asarray(batch.exact, dtype=bool),
        "cost": np.asarray(batch.cost, dtype=float),
        "residual": np.asarray(batch.residual, dtype=float),
        "bound": np.asarray(batch.bound, dtype=float),
        "residual_lower_bound": np.asarray(batch.residualLowerBound, dtype=float),
        "gap": np.asarray(batch.gap, dtype=float),
        "iterations": np.asarray(batch.iterations, dtype=np.int64),
        "views": views,
        "mean_reprojection_px": reprojection[0],
        "max_reprojection_px": reprojection[1],
        "mean_angular_deg": np.degrees(angular[0]),
        "max_angular_deg": np.degrees(angular[1]),
    }
    columns = record.point_columns(batch)
    for c in POINT_CSV_COLUMNS[len(_LEGACY_CSV_COLUMNS):]:
        table[c] = columns[c]
    return table


def per_point_table(batch: Any, tracks: np.ndarray) -> Dict[str, np.ndarray]:
    """The per-point arrays the writers use, from a TriangulationBatch and its (P, V, 2) input: the
    rows one (per_point_table_rows) with the per-view reductions over the (P, V) arrays."""
    seen = np.isfinite(np.asarray(tracks)[..., 0])
    rep, ang = batch.reprojectionErrors, batch.angularErrors
    return _table(batch, np.asarray(batch.method, dtype=np.int64), seen.sum(axis=1),
                  (_mean_finite(rep), _max_finite(rep)), (_mean_finite(ang), _max_finite(ang)))


def _reduce_rows(values: np.ndarray, order: np.ndarray, starts: np.ndarray, chunk: int = 1 << 20) -> Tuple[np.ndarray, np.ndarray]:
    """Per point (rows grouped by order, group g from starts[g]) the mean and max over the finite
    values; a chunk of about `chunk` rows at a time, so that the temporaries stay small."""
    values = np.asarray(values, dtype=float)
    G = len(starts)
    mean = np.full(G, np.nan)
    top = np.full(G, np.nan)
    g0 = 0
    while g0 < G:
        g1 = int(np.searchsorted(starts, starts[g0] + chunk, side="right"))
        g1 = min(G, max(g1, g0 + 1))
        r0 = int(starts[g0])
        r1 = int(starts[g1]) if g1 < G else len(order)
        a = values[order[r0:r1]]
        ok = np.isfinite(a)
        local = starts[g0:g1] - r0
        n = np.add.reduceat(ok.astype(np.int64), local)
        total = np.add.reduceat(np.where(ok, a, 0.0), local)
        high = np.maximum.reduceat(np.where(ok, a, -np.inf), local)
        np.divide(total, n, out=mean[g0:g1], where=n > 0)
        top[g0:g1] = np.where(n > 0, high, np.nan)
        g0 = g1
    return mean, top


def per_point_table_rows(batch: Any, obs: ObservationList) -> Dict[str, np.ndarray]:
    """The per-point arrays the writers use, from an ObservationBatch and its ObservationList (the
    batch's points are in ascending point_index, which is the order of point_ids)."""
    P = len(obs.point_ids)
    order = np.argsort(obs.point_index, kind="stable")
    views = np.asarray(batch.numObservations, dtype=np.int64)
    starts = np.concatenate([[0], np.cumsum(views)[:-1]]).astype(np.int64) if P else np.zeros(0, np.int64)
    mean_rep, max_rep = _reduce_rows(batch.reprojectionErrors, order, starts)
    mean_ang, max_ang = _reduce_rows(batch.angularErrors, order, starts)
    return _table(batch, np.full(P, int(batch.method), dtype=np.int64), views, (mean_rep, max_rep), (mean_ang, max_ang))


_LEGACY_CSV_COLUMNS = (
    "point_id",
    "x",
    "y",
    "z",
    "status",
    "status_code",
    "method",
    "exact",
    "cost",
    "residual",
    "bound",
    "residual_lower_bound",
    "gap",
    "iterations",
    "views",
    "mean_reprojection_px",
    "max_reprojection_px",
    "mean_angular_deg",
    "max_angular_deg",
)


def _record_csv_columns() -> Tuple[str, ...]:
    from . import record

    # status and views are legacy columns of the record's status and numObservations.
    taken = _LEGACY_CSV_COLUMNS + ("num_observations",)
    return _LEGACY_CSV_COLUMNS + tuple(c for c in record.table_columns(taken) if c not in taken)


#: The points CSV's columns: the historical ones, then every other per-point column of the record
#: (fisheyetri.record: certified_by, consensus_proven, solver_status, ..., num_inliers).
POINT_CSV_COLUMNS = _record_csv_columns()


def write_points_csv(f: TextIO, point_ids: Sequence[Any], table: Dict[str, np.ndarray]) -> int:
    """One row per point (every point, NaN coordinates where none is known); returns the rows."""
    from . import methodToString, statusToString

    w = csv.writer(f, lineterminator="\n")
    w.writerow(POINT_CSV_COLUMNS)
    X = table["points"]
    extra = POINT_CSV_COLUMNS[len(_LEGACY_CSV_COLUMNS):]
    # The record's further columns, as text: floats as _num, integers and booleans (0 / 1) as int.
    texts = [[_num(v) for v in table[c].tolist()] if table[c].dtype.kind == "f" else
             [str(int(v)) for v in table[c].tolist()] for c in extra]
    for i, label in enumerate(point_ids):
        st = int(table["status"][i])
        w.writerow(
            [
                label,
                _num(X[i, 0]),
                _num(X[i, 1]),
                _num(X[i, 2]),
                statusToString(st),
                st,
                methodToString(int(table["method"][i])),
                int(bool(table["exact"][i])),
                _num(table["cost"][i]),
                _num(table["residual"][i]),
                _num(table["bound"][i]),
                _num(table["residual_lower_bound"][i]),
                _num(table["gap"][i]),
                int(table["iterations"][i]),
                int(table["views"][i]),
                _num(table["mean_reprojection_px"][i]),
                _num(table["max_reprojection_px"][i]),
                _num(table["mean_angular_deg"][i]),
                _num(table["max_angular_deg"][i]),
            ]
            + [t[i] for t in texts]
        )
    return len(point_ids)


PLY_PROPERTIES = (
    ("double", "x"),
    ("double", "y"),
    ("double", "z"),
    ("int", "point_index"),
    ("uchar", "status"),
    ("uchar", "exact"),
    ("double", "cost"),
    ("double", "bound"),
    ("double", "gap"),
    ("uchar", "views"),
    ("double", "mean_reprojection_px"),
    ("double", "mean_angular_deg"),
)


def _integer_ids(point_ids: Optional[Sequence[Any]]) -> Optional[np.ndarray]:
    """The point ids as int64 when every one is a decimal integer that fits a PLY int (32 bits):
    int(str(p)) for each id. An integer array is taken as it is (no per-id work); other ids go
    through int() one at a time, in C (np.fromiter over map, no list in between): for a list of str,
    the readers' labels, numpy has no faster exact route (its str -> int64 cast calls int() per
    element, and building the str array alone costs about half of the loop)."""
    if point_ids is None or len(point_ids) == 0:
        return None
    if isinstance(point_ids, np.ndarray) and point_ids.ndim == 1 and point_ids.dtype.kind in "iu":
        if point_ids.min() < -(2**31) or point_ids.max() >= 2**31:
            return None
        return point_ids.astype(np.int64)
    try:
        ids = np.fromiter(map(int, map(str, point_ids)), dtype=np.int64, count=len(point_ids))
    except (ValueError, OverflowError):
        return None
    if ids.min() < -(2**31) or ids.max() >= 2**31:
        return None
    return ids


def _write_ply_rows_pyarrow(f: TextIO, table: Dict[str, np.ndarray], keep: np.ndarray, chunk: int = 1 << 18,
                            ids: Optional[np.ndarray] = None) -> bool:
    """The PLY vertex rows by pyarrow's CSV writer (space-separated, the shortest round-trip text of
    every float, as _num); False when pyarrow is not installed (the caller writes them itself)."""
    try:
        import io as _io

        import pyarrow as pa
        import pyarrow.csv as pacsv
    except ImportError:
        return False
    X = table["points"]
    options = pacsv.WriteOptions(include_header=False, delimiter=" ", quoting_style="none")
    for start in range(0, len(keep), chunk):
        k = keep[start : start + chunk]
        columns = {
            "x": X[k, 0], "y": X[k, 1], "z": X[k, 2], **({"point_id": ids[k]} if ids is not None else {}),
            "point_index": k.astype(np.int64),
            "status": table["status"][k].astype(np.int64), "exact": table["exact"][k].astype(np.uint8),
            "cost": table["cost"][k], "bound": table["bound"][k], "gap": table["gap"][k],
            "views": np.minimum(table["views"][k], 255).astype(np.int64),
            "mean_reprojection_px": table["mean_reprojection_px"][k], "mean_angular_deg": table["mean_angular_deg"][k],
        }
        buf = _io.BytesIO()
        pacsv.write_csv(pa.table(columns), buf, write_options=options)
        f.write(buf.getvalue().decode("ascii"))
    return True


def write_ply(f: TextIO, table: Dict[str, np.ndarray], comments: Sequence[str] = (),
              point_ids: Optional[Sequence[Any]] = None) -> int:
    """ASCII PLY of the points with finite coordinates: x y z, point_id (the user's point id, when
    point_ids are given and every one is an integer that fits 32 bits; else a comment says so) and,
    per vertex, point_index (the row in the CSV / order of first appearance), status (STATUS_*), exact
    (0/1), cost, bound (nan without one), gap, views, mean reprojection (px) and angular (deg) errors.
    Returns the vertex count."""
    X = table["points"]
    keep = np.flatnonzero(np.all(np.isfinite(X), axis=1))
    ids = _integer_ids(point_ids)
    f.write("ply\nformat ascii 1.0\n")
    for c in comments:
        f.write(f"comment {c}\n")
    if point_ids is not None and ids is None and len(point_ids):
        f.write("comment point ids are not all 32-bit integers: no point_id property; point_index is the row of "
                "the points CSV\n")
    f.write(f"element vertex {len(keep)}\n")
    for t, name in PLY_PROPERTIES:
        if name == "point_index" and ids is not None:
            f.write("property int point_id\n")
        f.write(f"property {t} {name}\n")
    f.write("end_header\n")
    if not _write_ply_rows_pyarrow(f, table, keep, ids=ids):
        _write_ply_rows_python(f, table, keep, ids=ids)
    return len(keep)


def _write_ply_rows_python(f: TextIO, table: Dict[str, np.ndarray], keep: np.ndarray,
                           ids: Optional[np.ndarray] = None, chunk: int = 1 << 16) -> None:
    """The PLY vertex rows without pyarrow, a chunk of rows per write: columns as Python lists, every
    float as repr() (the shortest round-trip text; 'nan', 'inf' as _num writes them); the point_id
    column before point_index when ids are given."""
    X = table["points"]
    for start in range(0, len(keep), chunk):
        k = keep[start : start + chunk]
        index = k.tolist() if ids is None else [f"{p} {i}" for p, i in zip(ids[k].tolist(), k.tolist())]
        columns = (
            X[k, 0].tolist(), X[k, 1].tolist(), X[k, 2].tolist(), index, table["status"][k].tolist(),
            table["exact"][k].astype(np.int64).tolist(), table["cost"][k].tolist(), table["bound"][k].tolist(),
            table["gap"][k].tolist(), np.minimum(table["views"][k], 255).tolist(),
            table["mean_reprojection_px"][k].tolist(), table["mean_angular_deg"][k].tolist(),
        )
        f.write("".join(f"{x!r} {y!r} {z!r} {i} {s} {e} {c!r} {b!r} {g!r} {v} {r!r} {a!r}\n"
                        for x, y, z, i, s, e, c, b, g, v, r, a in zip(*columns)))


def read_ply(path: str) -> Dict[str, np.ndarray]:
    """Reads back an ASCII PLY with one vertex element (as write_ply writes): name -> column."""
    with open(path, encoding="utf-8") as f:
        if f.readline().strip() != "ply":
            raise InputError(f"{path}: not a PLY file")
        if f.readline().strip() != "format ascii 1.0":
            raise InputError(f"{path}: only ASCII PLY is read")
        count, names, types = 0, [], []
        for line in f:
            parts = line.split()
            if not parts or parts[0] == "comment":
                continue
            if parts[0] == "element":
                if parts[1] != "vertex":
                    raise InputError(f"{path}: unexpected element {parts[1]}")
                count = int(parts[2])
            elif parts[0] == "property":
                types.append(parts[1])
                names.append(parts[2])
            elif parts[0] == "end_header":
                break
        rows = [next(f).split() for _ in range(count)]
    out: Dict[str, np.ndarray] = {}
    for k, (name, t) in enumerate(zip(names, types)):
        col = [r[k] for r in rows]
        out[name] = np.array(col, dtype=float if t in ("float", "double") else np.int64)
    return out


def write_colmap_points3d(
    f: TextIO, point_ids: Sequence[Any], table: Dict[str, np.ndarray], point2d_index: np.ndarray, tracks: np.ndarray
) -> int:
    """COLMAP ``points3D.txt`` of the points with finite coordinates and status OK, from the dense
    (P, V, 2) tracks: write_colmap_points3d_rows on their seen entries as rows (the same file).

    POINT3D_ID is the point_id when the labels are distinct positive integers, else the 1-based row;
    IMAGE_ID is camera_id + 1; POINT2D_IDX the observation's index among that camera's
    observations in file order; ERROR the mean reprojection error in pixels; colour grey.
    """
    tracks = np.asarray(tracks)
    p, v = np.nonzero(np.isfinite(tracks[..., 0]))
    rows = ObservationList(list(point_ids), p.astype(np.int64), v.astype(np.int32), tracks[p, v].astype(np.float64),
                           np.asarray(point2d_index)[p, v].astype(np.int64))
    return write_colmap_points3d_rows(f, point_ids, table, rows)


def write_colmap_points3d_rows(f: TextIO, point_ids: Sequence[Any], table: Dict[str, np.ndarray], obs: ObservationList) -> int:
    """write_colmap_points3d from an ObservationList: the same file (tracks in camera order)."""
    from . import STATUS_OK

    X = table["points"]
    P = len(point_ids)
    numeric = all(str(p).isdigit() and int(str(p)) > 0 for p in point_ids)
    numeric = numeric and len({int(str(p)) for p in point_ids}) == P
    keep = np.flatnonzero((table["status"] == STATUS_OK) & np.all(np.isfinite(X), axis=1))
    counts = np.bincount(obs.point_index, minlength=P)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.int64)
    order = np.lexsort((obs.camera_index, obs.point_index))
    mean_track = float(np.mean(counts[keep])) if len(keep) else 0.0
    f.write("# 3D point list with one line of data per point:\n")
    f.write("#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n")
    f.write(f"# Number of points: {len(keep)}, mean track length: {mean_track}\n")
    for i in keep:
        pid = int(str(point_ids[i])) if numeric else int(i) + 1
        err = table["mean_reprojection_px"][i]
        rows = order[starts[i] : starts[i] + counts[i]]
        track = []
        for r in rows:
            track += [str(int(obs.camera_index[r]) + 1), str(int(obs.point2d_index[r]))]
        f.write(
            " ".join([str(pid), _num(X[i, 0]), _num(X[i, 1]), _num(X[i, 2]), "128", "128", "128",
                      _num(err if np.isfinite(err) else 0.0)] + track)
            + "\n"
        )
    return len(keep)


def iter_chunks(n: int, size: int) -> Iterator[Tuple[int, int]]:
    """(start, stop) of consecutive chunks of at most size covering range(n)."""
    for start in range(0, n, size):
        yield start, min(n, start + size)
