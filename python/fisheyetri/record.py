# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""The point record: the one ordered field list every result carries (doc/layout.md, "The point
record"), as the C++ module exports it (``fisheyetri._core.RECORD_FIELDS``, from the X-macro lists
of ``opencv2/fisheyetri/point_record.hpp``), and the table columns derived from it.

Every per-point table of the package (the CLI's points CSV, ``certificates.csv``, the Dask
frame) is its legacy columns, in their historical order, followed by the columns of every record
field not among them (:func:`table_columns`), so a field added to the C++ list appears in each.
"""

from __future__ import annotations

import re
from typing import Any, Dict, List, Mapping, NamedTuple, Sequence, Tuple

import numpy as np

from . import _core

__all__ = ["RecordField", "FIELDS", "POINT_FIELDS", "columns_of", "table_columns", "point_columns", "column_dtypes", "defaults", "symmetric_from_columns"]


class RecordField(NamedTuple):
    """One field: its TriangulationResult name (an attribute of ``.solver`` for kind "solver"), its
    array name in ObservationBatch / TriangulationBatch, its kind ("point", "solver", "count" or
    "view"), numpy dtype name, the shape of one value (() for scalars), what it is and its value
    where a point has no result (a view does not see it)."""

    name: str
    batch_name: str
    kind: str
    dtype: str
    shape: Tuple[int, ...]
    doc: str
    default: Any


#: Every field of the record, in order.
FIELDS: Tuple[RecordField, ...] = tuple(
    RecordField(n, b, k, d, tuple(s), doc, v) for n, b, k, d, s, doc, v in _core.RECORD_FIELDS
)
#: The per-point fields (every kind but "view").
POINT_FIELDS: Tuple[RecordField, ...] = tuple(f for f in FIELDS if f.kind != "view")


def _snake(name: str) -> str:
    return re.sub(r"(?<!^)(?=[A-Z])", "_", name).lower()


def _components(f: RecordField) -> List[Tuple[int, ...]]:
    """The indices, into one value of the field, of its table columns: every component, except that
    a square matrix field (the covariance: the record's square matrices are symmetric) gives its
    upper triangle, row by row (00 01 02 11 12 22), each entry once."""
    if len(f.shape) == 2 and f.shape[0] == f.shape[1]:
        return [(i, j) for i in range(f.shape[0]) for j in range(i, f.shape[1])]
    return list(np.ndindex(*f.shape)) if f.shape else [()]


def columns_of(f: RecordField) -> List[str]:
    """The table columns of a per-point field: x, y, z for the point; snake_case of the array name
    for a scalar (residualLowerBound -> residual_lower_bound, solverGap -> solver_gap); one column
    per component otherwise (name_x, name_y, name_z for 3 values, name_0, name_1 for 2), and for a
    square matrix, symmetric, its upper triangle (covariances_00, _01, _02, _11, _12, _22: six
    columns for the 3 x 3 covariance; :func:`symmetric_from_columns` rebuilds the matrices)."""
    if f.name == "point":
        return ["x", "y", "z"]
    base = _snake(f.batch_name)
    if not f.shape:
        return [base]
    if len(f.shape) == 1:
        suffixes = ["x", "y", "z"] if f.shape[0] == 3 else [str(i) for i in range(f.shape[0])]
        return [f"{base}_{s}" for s in suffixes]
    return [f"{base}_" + "".join(str(i) for i in idx) for idx in _components(f)]


def symmetric_from_columns(f: RecordField, columns: Mapping[str, Any]) -> np.ndarray:
    """(P, k, k) matrices of a square matrix field from its upper-triangle table columns (as
    :func:`columns_of` names them; column name -> (P,) values, e.g. a CSV read back)."""
    if not (len(f.shape) == 2 and f.shape[0] == f.shape[1]):
        raise ValueError(f"{f.name} is not a square matrix field")
    names = columns_of(f)
    P = len(np.asarray(columns[names[0]]))
    out = np.empty((P,) + f.shape, dtype=f.dtype)
    for c, (i, j) in zip(names, _components(f)):
        out[:, i, j] = out[:, j, i] = np.asarray(columns[c], dtype=f.dtype)
    return out


def table_columns(legacy: Sequence[str]) -> Tuple[str, ...]:
    """The legacy columns, then every per-point record column not among them, in record order."""
    out = list(legacy)
    for f in POINT_FIELDS:
        out += [c for c in columns_of(f) if c not in out]
    return tuple(out)


def column_dtypes() -> Dict[str, Any]:
    """The numpy dtype of every per-point record column."""
    return {c: np.dtype(f.dtype).type for f in POINT_FIELDS for c in columns_of(f)}


def point_columns(batch: Any) -> Dict[str, np.ndarray]:
    """Column name -> (P,) array of every per-point record field of an ObservationBatch or a
    TriangulationBatch (views of the batch where it gives them)."""
    out: Dict[str, np.ndarray] = {}
    for f in POINT_FIELDS:
        a = np.asarray(getattr(batch, f.batch_name))
        for idx, c in zip(_components(f), columns_of(f)):
            out[c] = a[(slice(None),) + idx]
    return out


def defaults(P: int) -> Dict[str, np.ndarray]:
    """Column name -> (P,) array of every per-point record column at the value of a point without
    a result (the C++ defaults: NaN, STATUS_NOT_CONVERGED, 0, False, -1)."""
    out: Dict[str, np.ndarray] = {}
    for f in POINT_FIELDS:
        flat = np.asarray(f.default, dtype=f.dtype).reshape(-1)
        value = flat.reshape(f.shape) if flat.size == int(np.prod(f.shape)) else np.broadcast_to(flat[0], f.shape)
        for idx, c in zip(_components(f), columns_of(f)):
            out[c] = np.full(P, value[idx], dtype=f.dtype)
    return out
