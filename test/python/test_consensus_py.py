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


def test_inlier_rule_field_keyword_constants_and_range():
    assert (ft.INLIERS_MAX_CONSENSUS, ft.INLIERS_AT_POINT, ft.INLIERS_AT_POINT_MSAC) == (0, 1, 2)
    assert ft.TriangulationParams().inlierRule == ft.INLIERS_AT_POINT_MSAC  # the default
    assert ft.TriangulationParams(maxAngularError=TAU).inlierRule == ft.INLIERS_AT_POINT_MSAC
    p = ft.TriangulationParams(maxAngularError=TAU, inlierRule=ft.INLIERS_AT_POINT)
    assert p.inlierRule == ft.INLIERS_AT_POINT and "inlierRule=1" in repr(p)
    assert pickle.loads(pickle.dumps(p)) == p and p != ft.TriangulationParams(maxAngularError=TAU)
    p.inlierRule = ft.INLIERS_AT_POINT_MSAC
    assert p == ft.TriangulationParams(maxAngularError=TAU)
    p.inlierRule = ft.INLIERS_MAX_CONSENSUS
    assert p != ft.TriangulationParams(maxAngularError=TAU) and "inlierRule=0" in repr(p)
    for bad in (-1, 3):
        with pytest.raises(ft.error, match=f"inlierRule {bad} is not available"):
            ft.TriangulationParams(inlierRule=bad).check()
        with pytest.raises(ft.error, match="inlierRule"):
            ft.triangulateRays([[0, 0, 0], [1, 0, 0]], [[0, 0, 1], [-0.01, 0, 1]], maxAngularError=TAU, inlierRule=bad)


def protocol_tracks(n=8, k=3, P=60, seed=5):
    """n protocol cameras, P points (1 px noise), k views per track moved by 40-300 px (seeded)."""
    rig = ft.makeSyntheticInstance(numCameras=n, imageNoise=1.0, seed=seed, index=0)
    rng = np.random.default_rng(seed)
    X = rig.point + rng.uniform(-5, 5, size=(P, 3))
    tracks = np.stack([ft.projectPoints(X, c) for c in rig.cameras], axis=1)
    tracks = tracks + rng.uniform(-1, 1, size=tracks.shape)
    bad = np.zeros((P, n), bool)
    for p in range(P):
        for v in rng.choice(n, size=k, replace=False):
            r, a = rng.uniform(40.0, 300.0), rng.uniform(0.0, 2.0 * np.pi)
            moved = tracks[p, v] + r * np.array([np.cos(a), np.sin(a)])
            if np.all(np.isfinite(ft.liftPoints(moved.reshape(1, 2), rig.cameras[v]))):
                tracks[p, v], bad[p, v] = moved, True
    return rig.cameras, X, tracks, bad


def test_at_point_inliers_are_exactly_the_views_within_tau_at_the_point():
    cams, X, tracks, bad = protocol_tracks()
    default = ft.triangulatePoints(cams, tracks, maxAngularError=TAU, inlierRule=ft.INLIERS_MAX_CONSENSUS)
    at = ft.triangulatePoints(cams, tracks, maxAngularError=TAU, inlierRule=ft.INLIERS_AT_POINT)
    has_point = np.all(np.isfinite(at.points), axis=1)
    assert has_point.mean() > 0.95
    np.testing.assert_array_equal(at.inliers[has_point], at.angularErrors[has_point] <= TAU)
    # Never more views than the maximum consensus; proven only when none of it was dropped.
    n_at, n_max = at.inliers.sum(axis=1), default.inliers.sum(axis=1)
    assert np.all(n_at[has_point] <= n_max[has_point])
    assert not np.any(at.consensusProven & (n_at < n_max))
    truth = ~bad
    assert np.all(at.inliers == truth, axis=1).sum() >= np.all(default.inliers == truth, axis=1).sum()
    one = ft.triangulate(cams, tracks[7], maxAngularError=TAU, inlierRule=ft.INLIERS_AT_POINT)
    np.testing.assert_array_equal(one.inliers, at.inliers[7])
    np.testing.assert_array_equal(one.point, at.points[7])
    # The MSAC choice among fixed points: a fixed point too, never a higher truncated quadratic score.
    ms = ft.triangulatePoints(cams, tracks, maxAngularError=TAU, inlierRule=ft.INLIERS_AT_POINT_MSAC)
    ok = np.all(np.isfinite(ms.points), axis=1) & has_point
    np.testing.assert_array_equal(ms.inliers[ok], ms.angularErrors[ok] <= TAU)
    score = lambda b: np.sum(np.minimum(b.angularErrors ** 2, TAU ** 2), axis=1)  # noqa: E731
    # Contract check: the MSAC rule chooses among fixed points that include the at-point rule's, so
    # its score is never higher by construction (a check of the hand-over, not of the choice).
    assert np.all(score(ms)[ok] <= score(at)[ok])
    assert np.all(ms.inliers == truth, axis=1).sum() >= np.all(at.inliers == truth, axis=1).sum()


def test_default_rule_is_at_point_msac_bit_for_bit_in_every_entry_point():
    """maxAngularError alone gives, bit for bit, the at-point MSAC rule set explicitly, through
    triangulatePoints, triangulate, triangulateObservations, a TriangulationParams and
    fisheyetri.dask alike; and on the protocol tracks it is not the maximum consensus."""
    cams, X, tracks, bad = protocol_tracks()
    ms = ft.triangulatePoints(cams, tracks, maxAngularError=TAU, inlierRule=ft.INLIERS_AT_POINT_MSAC)
    mx = ft.triangulatePoints(cams, tracks, maxAngularError=TAU, inlierRule=ft.INLIERS_MAX_CONSENSUS)
    for default in (ft.triangulatePoints(cams, tracks, maxAngularError=TAU),
                    ft.triangulatePoints(cams, tracks, params=ft.TriangulationParams(maxAngularError=TAU))):
        np.testing.assert_array_equal(default.points, ms.points)
        np.testing.assert_array_equal(default.inliers, ms.inliers)
        np.testing.assert_array_equal(default.consensusProven, ms.consensusProven)
    assert np.any(np.any(ms.inliers != mx.inliers, axis=1))  # the default is not the maximum consensus
    truth = ~bad
    assert np.all(ms.inliers == truth, axis=1).sum() >= np.all(mx.inliers == truth, axis=1).sum()
    p = int(np.flatnonzero(np.any(ms.inliers != mx.inliers, axis=1))[0])
    one = ft.triangulate(cams, tracks[p], maxAngularError=TAU)
    np.testing.assert_array_equal(one.inliers, ms.inliers[p])
    np.testing.assert_array_equal(one.point, ms.points[p])
    P, n = tracks.shape[:2]
    obs = ft.triangulateObservations(cams, np.repeat(np.arange(P), n), np.tile(np.arange(n, dtype=np.int32), P),
                                     tracks.reshape(-1, 2), maxAngularError=TAU)
    np.testing.assert_array_equal(np.asarray(obs.points), ms.points)
    np.testing.assert_array_equal(np.asarray(obs.numInliers), ms.inliers.sum(axis=1))
    ftd = pytest.importorskip("fisheyetri.dask")
    pd = pytest.importorskip("pandas")
    frame = pd.DataFrame({"point_id": np.repeat(np.arange(P), n), "camera_id": np.tile(np.arange(n), P),
                          "u": tracks[..., 0].ravel(), "v": tracks[..., 1].ravel()})
    out = ftd.triangulate_observations(cams, frame, maxAngularError=TAU).compute(scheduler="synchronous")
    out = out.sort_values("point_id")
    np.testing.assert_array_equal(out[["x", "y", "z"]].to_numpy(), ms.points)
    np.testing.assert_array_equal(out["num_inliers"].to_numpy(), ms.inliers.sum(axis=1))


def test_at_point_msac_leaves_a_wide_fixed_point_for_the_inliers():
    X = np.array([0.0, 0.0, 10.0])
    centers = np.array([[-2, 0, 0], [0, 1, 0], [2, 0, 0], [0, -1, 0]], float)
    aims = np.tile(X, (4, 1))
    aims[3, 0] += 0.46  # 2.6 degrees off at X; the four views' optimum has it at 1.94 degrees
    at = ft.triangulateRays(centers, aims - centers, maxAngularError=TAU, inlierRule=ft.INLIERS_AT_POINT)
    assert list(at.inliers) == [True] * 4 and at.consensusProven
    ms = ft.triangulateRays(centers, aims - centers, maxAngularError=TAU, inlierRule=ft.INLIERS_AT_POINT_MSAC)
    assert list(ms.inliers) == [True, True, True, False] and not ms.consensusProven
    assert np.linalg.norm(ms.point - X) < 1e-6 and ms.angularErrors[3] > TAU


def test_at_point_drops_an_outlier_whose_cone_meets_the_inliers_but_misses_their_optimum():
    X = np.array([0.0, 0.0, 10.0])
    centers = np.array([[-2, 0, 0], [-1, 0.5, 0], [1, -0.5, 0], [2, 0, 0], [3, 0, 0]], float)
    aims = np.tile(X, (5, 1))
    aims[4, 1] += 0.5  # 2.7 degrees off at X, yet X + (0, 0.3, 0) has all five within 2 degrees
    m = ft.triangulateRays(centers, aims - centers, maxAngularError=TAU, inlierRule=ft.INLIERS_MAX_CONSENSUS)
    assert list(m.inliers) == [True] * 5 and m.consensusProven and m.angularErrors[4] > TAU
    r = ft.triangulateRays(centers, aims - centers, maxAngularError=TAU, inlierRule=ft.INLIERS_AT_POINT)
    assert list(r.inliers) == [True, True, True, True, False]
    assert not r.consensusProven and r.exact
    assert np.linalg.norm(r.point - X) < 1e-6 < np.linalg.norm(m.point - X)


def test_at_point_without_outliers_equals_auto_bit_for_bit():
    rig = ft.makeSyntheticInstance(numCameras=6, imageNoise=1.0, seed=4, index=0)
    rng = np.random.default_rng(4)
    X = rig.point + rng.uniform(-5, 5, size=(30, 3))
    tracks = np.stack([ft.projectPoints(X, c) for c in rig.cameras], axis=1) + rng.uniform(-1, 1, (30, 6, 2))
    auto = ft.triangulatePoints(rig.cameras, tracks)
    at = ft.triangulatePoints(rig.cameras, tracks, maxAngularError=math.radians(10.0), inlierRule=ft.INLIERS_AT_POINT)
    np.testing.assert_array_equal(auto.points, at.points)
    np.testing.assert_array_equal(auto.cost, at.cost)
    np.testing.assert_array_equal(auto.bound, at.bound)
    np.testing.assert_array_equal(auto.exact, at.exact)
    assert np.all(at.inliers) and np.all(at.consensusProven)
