# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""The point record: every field of fisheyetri._core.RECORD_FIELDS (the C++ X-macro lists of
point_record.hpp) appears on every surface, with the single call's value: ObservationBatch,
TriangulationBatch, TriangulationResult (and .solver), the pickles, the stubs, the CLI's points
CSV, certificates.csv and the Dask frame's columns."""

import pickle
from pathlib import Path

import numpy as np
import pytest

import fisheyetri as ft
from fisheyetri import io as ftio
from fisheyetri import record
from fisheyetri.retriangulate import CERTIFICATE_COLUMNS

KINDS = {"point", "solver", "count", "view"}


@pytest.fixture(scope="module")
def scene():
    """Six tracks over five views (one outlier view each), METHOD_SDP with outlier handling: the
    solver's report and consensusProven take values other than their defaults."""
    inst = ft.makeSyntheticInstance(numCameras=5, imageNoise=0.5, seed=3, index=0)
    cams = inst.cameras
    # One rig for every track: six points around instance 0's, projected into its cameras.
    rng = np.random.default_rng(5)
    pts = np.asarray(inst.point, float) + rng.normal(scale=1.0, size=(6, 3))
    uv = np.stack([np.asarray(ft.projectPoints(pts, c)).reshape(-1, 2) for c in cams], axis=1)
    assert np.all(np.isfinite(uv))
    uv = uv + rng.uniform(-0.5, 0.5, uv.shape)
    uv[:, 2] += 40.0  # an outlier view in every track
    params = dict(method=ft.METHOD_SDP, maxAngularError=np.radians(0.5))
    P, V = uv.shape[:2]
    pid = np.repeat(np.arange(P), V)
    cid = np.tile(np.arange(V, dtype=np.int32), P)
    batch = ft.triangulateObservations(cams, pid, cid, uv.reshape(-1, 2), **params)
    dense = ft.triangulatePoints(cams, uv, **params)
    single = [ft.triangulate(cams, uv[p], **params) for p in range(P)]
    return cams, uv, params, batch, dense, single


def value_of(result, f):
    if f.kind == "solver":
        return getattr(result.solver, f.name)
    if f.kind == "count":
        return int(np.sum(np.asarray(result.viewStatus) != ft.LIFT_NOT_OBSERVED)) if f.name == "numObservations" \
            else int(np.sum(result.inliers))
    return getattr(result, f.name)


def test_the_record_lists_every_field_once_with_a_known_kind():
    names = [f.batch_name for f in record.FIELDS]
    assert len(names) == len(set(names))
    assert {f.kind for f in record.FIELDS} == KINDS
    for expected in ("points", "consensusProven", "numInliers", "solverStatus", "solverIterations", "inliers"):
        assert expected in names


def test_every_field_is_in_both_batches_with_the_single_calls_value(scene):
    cams, uv, _, batch, dense, single = scene
    P, V = uv.shape[:2]
    for f in record.FIELDS:
        a, d = np.asarray(getattr(batch, f.batch_name)), np.asarray(getattr(dense, f.batch_name))
        assert a.dtype == np.dtype(f.dtype) and d.dtype == np.dtype(f.dtype), f.batch_name
        if f.kind == "view":
            assert a.shape == (P * V,) and d.shape == (P, V), f.name
            for p in range(P):
                want = np.asarray(getattr(single[p], f.name))
                np.testing.assert_array_equal(a[p * V : (p + 1) * V], want, err_msg=f.name)
                np.testing.assert_array_equal(d[p], want, err_msg=f.name)
        else:
            assert a.shape == (P,) + f.shape and d.shape == (P,) + f.shape, f.batch_name
            for p in range(P):
                want = np.asarray(value_of(single[p], f))
                if f.name == "solveTime":  # a clock reading: the same where the solver ran
                    assert (a[p] > 0) == (d[p] > 0) == (want > 0)
                    continue
                np.testing.assert_array_equal(a[p], want, err_msg=f.batch_name)  # bit for bit (NaN == NaN)
                np.testing.assert_array_equal(d[p], want, err_msg=f.batch_name)
    # The scene exercises the fields users could not see before: proofs and the SDP report.
    assert np.any(batch.consensusProven) and np.all(np.asarray(batch.solverIterations) > 0)


def test_every_field_survives_the_pickles(scene):
    *_, batch, dense, single = scene
    back, dback, sback = (pickle.loads(pickle.dumps(x)) for x in (batch, dense, single[0]))
    for f in record.FIELDS:
        np.testing.assert_array_equal(getattr(back, f.batch_name), getattr(batch, f.batch_name))
        np.testing.assert_array_equal(getattr(dback, f.batch_name), getattr(dense, f.batch_name))
        np.testing.assert_array_equal(np.asarray(value_of(sback, f)), np.asarray(value_of(single[0], f)))


def test_a_batch_pickled_before_a_field_existed_loads_with_its_default(scene):
    *_, batch, _, _ = scene
    state = batch.__getstate__()
    added = [f for f in record.POINT_FIELDS if f.kind in ("solver",) or f.name == "consensusProven"]
    for f in added:
        del state["arrays"][f.batch_name]
    back = ft.ObservationBatch.__new__(ft.ObservationBatch)
    back.__setstate__(state)
    for f in added:
        np.testing.assert_array_equal(getattr(back, f.batch_name), np.full(len(batch), f.default, dtype=f.dtype))
    np.testing.assert_array_equal(back.points, batch.points)


def test_every_field_is_in_the_stubs():
    stub = (Path(ft.__file__).resolve().parent / "_core.pyi").read_text()
    for cls in ("ObservationBatch", "TriangulationBatch"):
        body = stub.split(f"class {cls}:")[1].split("\nclass ")[0]
        for f in record.FIELDS:
            assert f"def {f.batch_name}(self)" in body, (cls, f.batch_name)
    body = stub.split("class TriangulationResult:")[1].split("\nclass ")[0]
    solver = stub.split("class SolverInfo:")[1].split("\nclass ")[0]
    for f in record.FIELDS:
        if f.kind in ("point", "view"):
            assert f"def {f.name}(self)" in body, f.name
        elif f.kind == "solver":
            assert f"def {f.name}(self)" in solver, f.name


def test_every_per_point_field_is_a_column_of_the_csv_the_certificates_and_the_dask_frame():
    dask = pytest.importorskip("fisheyetri.dask")
    for f in record.POINT_FIELDS:
        for c in record.columns_of(f):
            assert c in CERTIFICATE_COLUMNS, c
            assert c in dask.OUTPUT_COLUMNS and dask.OUTPUT_COLUMNS[c] == np.dtype(f.dtype).type, c
            # The points CSV's numObservations is its historical column "views".
            assert c in ftio.POINT_CSV_COLUMNS or (f.name == "numObservations" and "views" in ftio.POINT_CSV_COLUMNS), c


def test_the_csv_and_the_dask_frame_carry_the_batch_values(scene, tmp_path):
    cams, uv, params, batch, _, _ = scene
    P, V = uv.shape[:2]
    obs = ftio.ObservationList([str(p) for p in range(P)], np.repeat(np.arange(P), V).astype(np.int64),
                               np.tile(np.arange(V, dtype=np.int32), P), uv.reshape(-1, 2),
                               np.repeat(np.arange(P), V).astype(np.int64))
    table = ftio.per_point_table_rows(batch, obs)
    path = tmp_path / "points.csv"
    with open(path, "w", newline="") as f:
        ftio.write_points_csv(f, obs.point_ids, table)
    import csv

    rows = list(csv.DictReader(open(path)))
    assert tuple(rows[0].keys()) == ftio.POINT_CSV_COLUMNS
    got = [int(r["consensus_proven"]) for r in rows]
    assert got == np.asarray(batch.consensusProven, dtype=int).tolist()
    assert [int(r["solver_iterations"]) for r in rows] == np.asarray(batch.solverIterations).tolist()
    assert [float(r["solver_gap"]) for r in rows] == np.asarray(batch.solverGap).tolist()
    dask = pytest.importorskip("fisheyetri.dask")
    import pandas as pd

    frame = pd.DataFrame({"point_id": obs.point_index, "camera_id": obs.camera_index, "u": obs.uv[:, 0], "v": obs.uv[:, 1]})
    out = dask.triangulate_frame(frame, cams, params)
    assert list(out.columns) == list(dask.OUTPUT_COLUMNS)
    columns = record.point_columns(batch)
    for c in dask.OUTPUT_COLUMNS:
        if c not in ("point_id", "solver_solve_time"):  # a clock reading differs between the two calls
            np.testing.assert_array_equal(out[c].to_numpy(), columns[c], err_msg=c)


def test_the_covariance_is_six_upper_triangle_columns_that_read_back_to_the_matrices(scene, tmp_path):
    """The tables carry the symmetric covariance once (covariances_00 _01 _02 _11 _12 _22); the
    points CSV read back rebuilds the batch's (P, 3, 3) matrices bit for bit (repr round trip)."""
    cams, uv, params, _, _, _ = scene
    P, V = uv.shape[:2]
    cov = next(f for f in record.POINT_FIELDS if f.name == "covariance")
    names = record.columns_of(cov)
    assert names == ["covariances_00", "covariances_01", "covariances_02", "covariances_11", "covariances_12", "covariances_22"]
    for table in (ftio.POINT_CSV_COLUMNS, CERTIFICATE_COLUMNS):
        assert [c for c in table if c.startswith("covariances_")] == names
    pid = np.repeat(np.arange(P), V).astype(np.int64)
    cid = np.tile(np.arange(V, dtype=np.int32), P)
    batch = ft.triangulateObservations(cams, pid, cid, uv.reshape(-1, 2), **dict(params, uncertainty=ft.UNCERTAINTY_ALL))
    C = np.asarray(batch.covariances)
    assert C.shape == (P, 3, 3) and np.all(np.isfinite(C))
    obs = ftio.ObservationList([str(p) for p in range(P)], pid, cid, uv.reshape(-1, 2), pid)
    path = tmp_path / "points.csv"
    with open(path, "w", newline="") as f:
        ftio.write_points_csv(f, obs.point_ids, ftio.per_point_table_rows(batch, obs))
    import csv

    rows = list(csv.DictReader(open(path)))
    back = record.symmetric_from_columns(cov, {c: [float(r[c]) for r in rows] for c in names})
    np.testing.assert_array_equal(back, C)
    # The defaults of a point without a result: six NaN columns.
    d = record.defaults(2)
    assert all(np.all(np.isnan(d[c])) for c in names) and "covariances_10" not in d
    dask = pytest.importorskip("fisheyetri.dask")
    assert [c for c in dask.OUTPUT_COLUMNS if c.startswith("covariances_")] == names
