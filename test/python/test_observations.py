# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""ft.triangulateObservations: observation rows in any order give triangulatePoints' results bit
for bit; the batch's arrays are read-only views; pickling; the integer checks of the binding."""

import pickle

import numpy as np
import pytest

import fisheyetri as ft


def scene(P=200, V=5, seed=4):
    """P points over instance 0's rig of V cameras, each seen by a random subset (some by one view),
    as the dense (P, V, 2) tracks and as shuffled rows with point indices 5p + 2."""
    inst = ft.makeSyntheticInstance(numCameras=V, seed=seed, imageNoise=1.0, calibrationError=0.5)
    rng = np.random.default_rng(seed)
    X = np.asarray(inst.point) + rng.uniform(-3, 3, size=(P, 3))
    tracks = np.stack([ft.projectPoints(X, c).reshape(-1, 2) for c in inst.trueCameras], axis=1)
    tracks += rng.uniform(-1, 1, size=tracks.shape)
    for p in range(P):
        keep = rng.choice(V, size=rng.integers(1, V + 1), replace=False)
        mask = np.ones(V, bool)
        mask[keep] = False
        tracks[p, mask] = np.nan
    p_idx, v_idx = np.nonzero(np.isfinite(tracks[..., 0]))
    order = rng.permutation(len(p_idx))
    return inst.cameras, tracks, 5 * p_idx[order] + 2, v_idx[order], tracks[p_idx[order], v_idx[order]]


def same(a, b):
    return np.array_equal(np.asarray(a), np.asarray(b), equal_nan=True)


def test_shuffled_rows_match_triangulate_points_bit_for_bit():
    cams, tracks, pid, cid, uv = scene()
    dense = ft.triangulatePoints(cams, tracks)
    b = ft.triangulateObservations(cams, pid, cid, uv)
    P = tracks.shape[0]
    seen = np.isfinite(tracks[..., 0]).any(axis=1)
    assert len(b) == seen.sum()
    assert same(b.pointIndices, 5 * np.flatnonzero(seen) + 2)
    for name in ("points", "status", "exact", "cost", "residual", "bound", "residualLowerBound", "gap", "certifiedBy",
                 "iterations"):
        assert same(getattr(b, name), getattr(dense, name)[seen]), name
    p = (pid - 2) // 5
    for name in ("angularErrors", "reprojectionErrors", "viewStatus"):
        assert same(getattr(b, name), getattr(dense, name)[p, cid]), name
    assert same(b.numObservations, np.isfinite(tracks[..., 0]).sum(axis=1)[seen])
    # Without outlier handling: the dense path's inliers; a point with a solve keeps every row, one
    # without (fewer than two views here) keeps none.
    assert same(b.inliers.astype(bool), dense.inliers[p, cid])
    solved = (b.status != ft.STATUS_DEGENERATE) & (b.status != ft.STATUS_OUTSIDE_VALID_REGION)
    assert same(b.numInliers, np.where(solved, b.numObservations, 0))
    assert (b.status == ft.STATUS_OK).sum() > 0.6 * P and (b.status == ft.STATUS_DEGENERATE).any()


def test_arrays_are_read_only_views_that_keep_the_batch_alive():
    cams, _, pid, cid, uv = scene(P=50)
    b = ft.triangulateObservations(cams, pid, cid, uv)
    points = b.points
    assert points.shape == (len(b), 3) and points.dtype == np.float64
    assert not points.flags.writeable
    with pytest.raises(ValueError):
        points[0, 0] = 1.0
    assert np.shares_memory(points, b.points)  # a view of the batch, not a copy per access
    assert b.pointIndices.dtype == np.int64 and b.exact.dtype == np.bool_ and b.viewStatus.dtype == np.int32
    expected = points.copy()
    del b
    assert same(points, expected)  # the view keeps its batch alive


def test_observation_batch_pickles():
    cams, _, pid, cid, uv = scene(P=40)
    b = ft.triangulateObservations(cams, pid, cid, uv, method=ft.METHOD_ALGEBRAIC)
    c = pickle.loads(pickle.dumps(b))
    assert c.method == ft.METHOD_ALGEBRAIC and len(c) == len(b)
    for name in ("pointIndices", "points", "status", "exact", "cost", "bound", "residual", "numInliers", "angularErrors",
                 "reprojectionErrors", "viewStatus", "inliers"):
        assert same(getattr(c, name), getattr(b, name)), name
    with pytest.raises(ft.error, match="state"):
        ft.ObservationBatch.__new__(ft.ObservationBatch).__setstate__({"version": 2})


def test_any_integer_dtype_is_accepted_and_values_beyond_the_cpp_types_are_errors():
    cams, _, pid, cid, uv = scene(P=30)
    uv32 = uv.astype(np.float32)
    ref = ft.triangulateObservations(cams, pid, cid, uv32.astype(float))
    alt = ft.triangulateObservations(cams, pid.astype(np.uint32), cid.astype(np.int8), uv32)
    assert same(alt.points, ref.points)
    bad = cid.astype(np.int64)
    bad[3] = 2**40  # would wrap to 0 as int32
    with pytest.raises(ft.error, match="row 3 has camera index 1099511627776"):
        ft.triangulateObservations(cams, pid, bad, uv)
    with pytest.raises(ft.error, match="integer dtype"):
        ft.triangulateObservations(cams, pid.astype(float), cid, uv)
    with pytest.raises(ft.error, match="beyond int64"):
        ft.triangulateObservations(cams, np.full(len(pid), 2**63 + 5, dtype=np.uint64), cid, uv)
    with pytest.raises(ft.error, match="imagePoints has"):
        ft.triangulateObservations(cams, pid, cid, uv[:-1])
    with pytest.raises(ft.error, match="camera indices"):
        ft.triangulateObservations(cams, pid, cid[:-1], uv)
    with pytest.raises(ft.error, match="both observe point"):
        ft.triangulateObservations(cams, np.r_[pid, pid[:1]], np.r_[cid, cid[:1]], np.r_[uv, uv[:1]])


def test_progress_is_called_and_its_exception_stops_the_call():
    cams, _, pid, cid, uv = scene(P=300)
    calls = []
    b = ft.triangulateObservations(cams, pid, cid, uv, lambda done, total: calls.append((done, total)))
    assert calls and calls[-1] == (len(b), len(b))
    assert all(d1 < d2 for (d1, _), (d2, _) in zip(calls, calls[1:]))

    def stop(done, total):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        ft.triangulateObservations(cams, pid, cid, uv, stop)


def test_the_vectorized_readers_agree_with_the_row_by_row_scan(tmp_path):
    from fisheyetri import io as ftio

    cams, tracks, pid, cid, uv = scene(P=80)
    labels = np.array([f"pt{p}" for p in pid])  # text labels: first-appearance order, not numeric
    path = tmp_path / "obs.csv"
    with open(path, "w") as f:
        f.write("u,point_id,extra,camera_id,v\n")  # columns in any order, an extra one ignored
        for k in range(len(pid)):
            f.write(f"{float(uv[k, 0])!r},{labels[k]},x,{cid[k]},{float(uv[k, 1])!r}\n")
    engines = ["python", "numpy"]
    try:
        import pyarrow  # noqa: F401

        engines.append("pyarrow")
    except ImportError:
        pass
    got = {e: ftio.read_observation_list(str(path), len(cams), engine=e) for e in engines}
    ref = got["python"]
    _, first = np.unique(labels, return_index=True)
    assert ref.point_ids == list(labels[np.sort(first)])
    for e, obs in got.items():
        assert obs.point_ids == ref.point_ids, e
        for name in ("point_index", "camera_index", "uv", "point2d_index"):
            assert np.array_equal(getattr(obs, name), getattr(ref, name)), (e, name)
        assert obs.per_camera == ref.per_camera
    dense = ftio.read_observations(str(path), len(cams))
    assert np.array_equal(np.isfinite(dense.tracks[..., 0]).sum(), len(pid))
