# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Pickle states of TriangulationResult and TriangulationBatch: named fields with a version number,
and the positional tuples of version 1 still load."""

import pickle

import numpy as np
import pytest

import fisheyetri as ft

RESULT_FIELDS = ["point", "status", "method", "cost", "residual", "bound", "residualLowerBound", "gap", "exact",
                 "certifiedBy", "iterations", "angularErrors", "reprojectionErrors", "viewStatus", "solver",
                 "inliers", "consensusProven", "covariance", "distanceInterval", "direction"]
SOLVER_FIELDS = ["status", "statusName", "iterations", "primalObjective", "dualObjective", "primalResidual",
                 "dualResidual", "gap", "solveTime"]


@pytest.fixture(scope="module")
def sdp_result():
    inst = ft.makeSyntheticInstance(numCameras=3, imageNoise=1.0, seed=4, index=1)
    res = ft.triangulate(inst.cameras, inst.imagePoints, method=ft.METHOD_SDP)
    assert res.solver.iterations > 0
    return res


# The fields a version-1 state carries (inliers and consensusProven came later).
LEGACY_FIELDS = RESULT_FIELDS[:15]


def assert_same_result(a, b, fields=RESULT_FIELDS):
    for name in fields:
        if name == "solver":
            continue
        x, y = np.asarray(getattr(a, name)), np.asarray(getattr(b, name))
        assert np.array_equal(x, y, equal_nan=x.dtype.kind == "f"), name
    for name in SOLVER_FIELDS:
        assert getattr(a.solver, name) == getattr(b.solver, name), name


def version1_state(r):
    """The positional tuple the bindings wrote before the versioned state."""
    s = r.solver
    solver = (s.status, s.statusName, s.iterations, s.primalObjective, s.dualObjective, s.primalResidual,
              s.dualResidual, s.gap, s.solveTime)
    return (tuple(r.point), r.status, r.method, r.cost, r.residual, r.bound, r.residualLowerBound, r.gap, r.exact,
            r.iterations, list(r.angularErrors), list(r.reprojectionErrors), list(r.viewStatus), solver, r.certifiedBy)


def test_result_state_names_every_attribute_and_round_trips(sdp_result):
    state = sdp_result.__getstate__()
    assert state["version"] == 2 and list(state["fields"]) == RESULT_FIELDS
    assert state["fields"]["solver"] == {"version": 2, "fields": {n: getattr(sdp_result.solver, n) for n in SOLVER_FIELDS}}
    assert state["fields"]["viewStatus"] == list(sdp_result.viewStatus)
    for proto in range(2, pickle.HIGHEST_PROTOCOL + 1):
        assert_same_result(pickle.loads(pickle.dumps(sdp_result, protocol=proto)), sdp_result)


@pytest.mark.parametrize("length", [13, 14, 15])
def test_version1_result_tuples_still_load(sdp_result, length):
    back = ft.TriangulationResult.__new__(ft.TriangulationResult)
    back.__setstate__(version1_state(sdp_result)[:length])
    if length == 15:
        assert_same_result(back, sdp_result, LEGACY_FIELDS)
    else:
        assert back.certifiedBy == 0 and back.cost == sdp_result.cost
        assert (back.solver.iterations > 0) == (length == 14)


def test_batch_state_is_versioned_and_version1_loads():
    inst = ft.makeSyntheticInstance(numCameras=3, imageNoise=1.0, seed=6)
    tracks = np.stack([inst.imagePoints, inst.imagePoints + 1.0, np.full_like(inst.imagePoints, np.nan)])
    batch = ft.triangulatePoints(inst.cameras, tracks, method=ft.METHOD_LOCAL)
    state = batch.__getstate__()
    assert state["version"] == 2 and state["numViews"] == 3 and len(state["results"]) == 3
    back = pickle.loads(pickle.dumps(batch))
    for a, b in zip(back, batch):
        assert_same_result(a, b)
    np.testing.assert_array_equal(back.viewStatus, batch.viewStatus)
    old = ft.TriangulationBatch.__new__(ft.TriangulationBatch)
    old.__setstate__((3, [version1_state(r) for r in batch]))
    assert len(old) == 3
    for a, b in zip(old, batch):
        assert_same_result(a, b, LEGACY_FIELDS)


@pytest.mark.parametrize("state, message", [
    ({"version": 9, "fields": {}}, "version 9"),
    ({"version": 2, "fields": {"colour": 1}}, "unknown field 'colour'"),
    ({"version": 2, "fields": {"point": [1.0, 2.0]}}, "point"),
    ({"version": 2, "fields": {"solver": (1, 2)}}, "solver"),
    ((1, 2, 3), "13- to 15-tuple"),
    ([1, 2], "must be a dict"),
])
def test_bad_result_states_raise_error(state, message):
    r = ft.TriangulationResult.__new__(ft.TriangulationResult)
    with pytest.raises(ft.error, match=message):
        r.__setstate__(state)


def test_bad_batch_states_raise_error():
    b = ft.TriangulationBatch.__new__(ft.TriangulationBatch)
    with pytest.raises(ft.error, match="numViews"):
        b.__setstate__({"version": 2, "results": []})
    with pytest.raises(ft.error, match="numViews must be >= 0"):
        b.__setstate__({"version": 2, "numViews": -1, "results": []})
