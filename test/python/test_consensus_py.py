# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Outlier views from Python: the maxAngularError / minTriangulationAngle keywords and fields,
the inliers and consensusProven results (per point and batch), pickling, the CLI flags."""

import math
import pickle

import numpy as np
import pytest

import fisheyetri as ft

TAU = math.radians(2.0)


def outlier_tracks(n=6, P=40, bad_view=2, seed=3):
    """A rig of n protocol cameras and P points (1 px noise); view `bad_view` moved by 150 px."""
    rig = ft.makeSyntheticInstance(numCameras=n, imageNoise=1.0, seed=seed, index=0)
    rng = np.random.default_rng(seed)
    X = rig.point + rng.uniform(-5, 5, size=(P, 3))
    tracks = np.stack([ft.projectPoints(X, c) for c in rig.cameras], axis=1)
    tracks = tracks + rng.uniform(-1, 1, size=tracks.shape)
    tracks[:, bad_view] += [150.0, -40.0]
    return rig.cameras, X, tracks


def test_params_fields_keywords_and_ranges():
    p = ft.TriangulationParams(maxAngularError=TAU, minTriangulationAngle=0.01, consensusMaxProofViews=8)
    assert p.maxAngularError == TAU and p.minTriangulationAngle == 0.01 and p.consensusMaxProofViews == 8
    assert pickle.loads(pickle.dumps(p)) == p
    d = ft.TriangulationParams()
    assert d.maxAngularError == 0.0 and d.minTriangulationAngle == 0.0 and d.consensusMaxProofViews == 16
    for bad in (float("nan"), -0.1, math.pi / 2):
        with pytest.raises(ft.error, match="maxAngularError"):
            ft.TriangulationParams(maxAngularError=bad).check()
    with pytest.raises(ft.error, match="minTriangulationAngle"):
        ft.TriangulationParams(minTriangulationAngle=-1.0).check()
    assert ft.statusToString(ft.STATUS_LOW_PARALLAX) == "LOW_PARALLAX"
    assert ft.statusToString(ft.STATUS_NO_CONSENSUS) == "NO_CONSENSUS"
    assert (ft.STATUS_LOW_PARALLAX, ft.STATUS_NO_CONSENSUS) == (6, 7)


def test_outlier_view_is_left_out_per_point_and_in_the_batch():
    cams, X, tracks = outlier_tracks()
    off = ft.triangulatePoints(cams, tracks)
    on = ft.triangulatePoints(cams, tracks, maxAngularError=TAU)
    assert on.inliers.dtype == np.bool_ and on.inliers.shape == tracks.shape[:2]
    assert np.all(off.inliers) and not np.any(off.consensusProven)
    assert np.mean(~on.inliers[:, 2]) >= 0.95
    assert np.mean(on.consensusProven) >= 0.95
    err_on = np.linalg.norm(on.points - X, axis=1)
    err_off = np.linalg.norm(off.points - X, axis=1)
    assert np.median(err_on) < 0.5 * np.median(err_off)
    one = ft.triangulate(cams, tracks[0], maxAngularError=TAU)
    np.testing.assert_array_equal(one.inliers, on.inliers[0])
    assert one.inliers.dtype == np.bool_
    assert one.consensusProven == bool(on.consensusProven[0])
    # Outlier views keep their errors.
    assert np.all(np.isfinite(one.angularErrors)) and np.all(np.isfinite(one.reprojectionErrors))
    back = pickle.loads(pickle.dumps(one))
    np.testing.assert_array_equal(back.inliers, one.inliers)
    assert back.consensusProven == one.consensusProven
    batch_back = pickle.loads(pickle.dumps(on))
    np.testing.assert_array_equal(batch_back.inliers, on.inliers)


def test_no_consensus_and_low_parallax_statuses():
    r = ft.triangulateRays([[0, 0, 0], [1, 0, 0]], [[-1, 0, 1], [1, 0, 1]], maxAngularError=TAU)
    assert r.status == ft.STATUS_NO_CONSENSUS and np.all(np.isnan(r.point))
    assert not np.any(r.inliers)
    X = np.array([0.3, -0.2, 100.0])
    centers = np.array([[0.0, 0, 0], [0.01, 0, 0]])
    r = ft.triangulateRays(centers, X - centers, minTriangulationAngle=math.radians(1.0))
    assert r.status == ft.STATUS_LOW_PARALLAX and np.all(np.isfinite(r.point))
