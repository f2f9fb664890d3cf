# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""triangulateObservations past one machine, on Dask DataFrames (the optional extra
``fisheyetri[dask]``: dask[dataframe], distributed, pyarrow).

>>> import dask.dataframe as dd
>>> import fisheyetri.dask as ftd
>>> obs = dd.read_parquet("observations.parquet")         # point_id, camera_id, u, v
>>> points = ftd.triangulate_observations(cameras, obs)   # lazy: point_id, x, y, z, status, ...
>>> points.to_parquet("points.parquet")

The observations are shuffled by point_id, so that every point's rows meet in one partition;
each partition is then one triangulateObservations() call (the GIL released, one C++ thread by
default: the parallelism is Dask's). The cameras are one task of the graph, so each worker
fetches them once, whatever the number of partitions. ``import fisheyetri`` does not import this
module (nor dask).
"""

from __future__ import annotations

from typing import Any, Dict, Sequence

import numpy as np
import pandas as pd

import dask
import dask.dataframe as dd

import fisheyetri as ft
from fisheyetri import record

__all__ = ["OUTPUT_COLUMNS", "triangulate_observations", "triangulate_frame"]

_LEGACY_COLUMNS = {
    "point_id": np.int64,
    "x": np.float64,
    "y": np.float64,
    "z": np.float64,
    "status": np.int32,
    "exact": np.bool_,
    "cost": np.float64,
    "bound": np.float64,
    "num_inliers": np.int32,
}

#: The columns of the result and their dtypes: the historical ones, then every other per-point
#: column of the point record (fisheyetri.record: residual, ..., consensus_proven, solver_status, ...).
OUTPUT_COLUMNS = {
    **_LEGACY_COLUMNS,
    **{c: record.column_dtypes()[c] for c in record.table_columns(tuple(_LEGACY_COLUMNS)) if c not in _LEGACY_COLUMNS},
}

INPUT_COLUMNS = ("point_id", "camera_id", "u", "v")


def _empty() -> pd.DataFrame:
    return pd.DataFrame({name: np.empty(0, dtype=t) for name, t in OUTPUT_COLUMNS.items()})


def triangulate_frame(frame: pd.DataFrame, cameras: Sequence[ft.Camera], params: Dict[str, Any]) -> pd.DataFrame:
    """One pandas DataFrame of observations (point_id, camera_id, u, v; every point's rows in it)
    -> one row per point (OUTPUT_COLUMNS), in ascending point_id."""
    if len(frame) == 0:
        return _empty()
    uv = np.empty((len(frame), 2))
    uv[:, 0] = frame["u"].to_numpy(dtype=np.float64)
    uv[:, 1] = frame["v"].to_numpy(dtype=np.float64)
    b = ft.triangulateObservations(
        cameras, frame["point_id"].to_numpy(dtype=np.int64), frame["camera_id"].to_numpy(dtype=np.int64), uv, **params
    )
    columns = record.point_columns(b)
    columns["point_id"] = np.asarray(b.pointIndices)
    return pd.DataFrame({c: np.array(columns[c], dtype=t) for c, t in OUTPUT_COLUMNS.items()})


def triangulate_observations(
    cameras: Sequence[ft.Camera], observations: "dd.DataFrame", npartitions: Any = None, **params: Any
) -> "dd.DataFrame":
    """Triangulates every point of a Dask DataFrame of observations.

    cameras: the V fisheyetri.Camera (camera_id indexes them); picklable, sent once per worker.
    observations: a Dask (or pandas) DataFrame with the columns point_id (integers >= 0),
    camera_id (in [0, V)), u, v (pixels); other columns are ignored.
    npartitions: of the shuffle by point_id (default: the input's).
    params: TriangulationParams fields as keywords (method=ft.METHOD_AUTO, ...), or params=; with
    maxAngularError > 0 the inlier rule is the library's default, ft.INLIERS_AT_POINT_MSAC, unless
    inlierRule= says (ft.INLIERS_MAX_CONSENSUS: the proof-first rule, doc/inlier_rules.md).
    Returns a lazy Dask DataFrame with the columns of OUTPUT_COLUMNS, one row per point, each
    partition in ascending point_id. Misuse (a camera index outside [0, V), a (point, camera)
    pair twice, ...) raises fisheyetri.error when the result is computed.
    """
    if isinstance(observations, pd.DataFrame):
        observations = dd.from_pandas(observations, npartitions=1)
    missing = [c for c in INPUT_COLUMNS if c not in observations.columns]
    if missing:
        raise ValueError(f"triangulate_observations: observations lacks the columns {', '.join(missing)}")
    ft.triangulateObservations([], np.empty(0, np.int64), np.empty(0, np.int32), np.empty((0, 2)), **params)  # settings
    rig = dask.delayed(list(cameras), pure=True, traverse=False)
    shuffled = observations[list(INPUT_COLUMNS)].shuffle(on="point_id", npartitions=npartitions)
    return shuffled.map_partitions(triangulate_frame, rig, dict(params), meta=_empty())
