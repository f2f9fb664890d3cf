# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Tests of the Python bindings (fisheyetri._core through the package fisheyetri).

Reference values come from independent sources: a numpy re-implementation of the unified model
and of the algebraic method, cv2.omnidir.projectPoints, and the documented invariants (a
noise-free instance is recovered exactly; METHOD_LOCAL reaches the optimum METHOD_AUTO certifies).
"""

import copy
import importlib.metadata
import os
import pickle
import subprocess
import sys
import sysconfig
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import fisheyetri as ft
from gil_probe import spin_during_long_call

HERE = Path(__file__).resolve().parent


# ---------------------------------------------------------------------------------------------
# numpy reference implementations


def lift_reference(uv, cam):
    """Unified-model inverse (Chesi 2014 eqs. 12-15) for a camera without distortion."""
    assert not np.any(cam.D)
    m = np.linalg.solve(cam.K, np.column_stack([uv, np.ones(len(uv))]).T).T[:, :2]
    r2 = np.sum(m * m, axis=1)
    factor = (cam.xi + np.sqrt(1.0 + (1.0 - cam.xi**2) * r2)) / (r2 + 1.0)
    Xs = np.column_stack([factor[:, None] * m, factor - cam.xi])
    return Xs / np.linalg.norm(Xs, axis=1, keepdims=True)


def world_rays(cams, uv):
    centers = np.array([c.center for c in cams])
    bearings = np.array([c.R.T @ lift_reference(p[None], c)[0] for c, p in zip(cams, uv)])
    return centers, bearings


def algebraic_reference(cams, uv):
    """min_x sum_i ||(I - w_i w_i^T)(x - c_i)||^2 on rays normalized to the rig's scale."""
    centers, w = world_rays(cams, uv)
    origin = centers.mean(axis=0)
    scale = np.max(np.linalg.norm(centers - origin, axis=1))
    cn = (centers - origin) / scale
    A = np.zeros((3, 3))
    rhs = np.zeros(3)
    for c, wi in zip(cn, w):
        P = np.eye(3) - np.outer(wi, wi)
        A += P
        rhs += P @ c
    return origin + scale * np.linalg.solve(A, rhs)


def cost_reference(cams, uv, x):
    """g(x) = mean_i cos(theta_i), and the angles theta_i."""
    centers, w = world_rays(cams, uv)
    d = x - centers
    u = d / np.linalg.norm(d, axis=1, keepdims=True)
    cos = np.sum(u * w, axis=1)
    theta = np.arctan2(np.linalg.norm(np.cross(d, w), axis=1), np.sum(d * w, axis=1))
    return cos.mean(), theta


def random_rotation(rng):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def imageable_points(cam, rng, n, max_angle):
    """World points whose camera-frame rays lie within max_angle of the optical axis."""
    cos_t = rng.uniform(np.cos(max_angle), 1.0, n)
    phi = rng.uniform(0, 2 * np.pi, n)
    sin_t = np.sqrt(1 - cos_t**2)
    rays = np.column_stack([sin_t * np.cos(phi), sin_t * np.sin(phi), cos_t])
    X_cam = rays * rng.uniform(0.5, 20.0, (n, 1))
    return (cam.R.T @ (X_cam - cam.t).T).T


# ---------------------------------------------------------------------------------------------
# module surface


def test_version_matches_distribution():
    assert isinstance(ft.__version__, str) and ft.__version__
    try:
        assert importlib.metadata.version("fisheyetri") == ft.__version__
    except importlib.metadata.PackageNotFoundError:  # a plain CMake build on PYTHONPATH
        pass


def test_constants_and_names():
    assert (ft.METHOD_ALGEBRAIC, ft.METHOD_LOCAL, ft.METHOD_SDP) == (0, 1, 2)
    assert ft.STATUS_OK == 0 and ft.LIFT_OK == 0
    statuses = {
        ft.STATUS_OK: "OK",
        ft.STATUS_DEGENERATE: "DEGENERATE",
        ft.STATUS_BEHIND_CAMERA: "BEHIND_CAMERA",
        ft.STATUS_OUTSIDE_VALID_REGION: "OUTSIDE_VALID_REGION",
        ft.STATUS_NOT_CERTIFIED: "NOT_CERTIFIED",
        ft.STATUS_NOT_CONVERGED: "NOT_CONVERGED",
        ft.STATUS_AT_INFINITY: "AT_INFINITY",
    }
    assert ft.STATUS_AT_INFINITY == 8
    for code, name in statuses.items():
        assert ft.statusToString(code) == name
    assert ft.statusToString(99) == "UNKNOWN"
    assert [ft.methodToString(m) for m in (0, 1, 2, 7)] == ["ALGEBRAIC", "LOCAL", "SDP", "UNKNOWN"]
    assert len({ft.LIFT_OK, ft.LIFT_OUTSIDE_MODEL, ft.LIFT_NOT_CONVERGED, ft.LIFT_OUTSIDE_IMAGE, ft.LIFT_NOT_FINITE, ft.LIFT_NOT_OBSERVED}) == 6
    assert issubclass(ft.error, Exception) and ft.error.__name__ == "error"
    assert set(ft.__all__) <= set(dir(ft))


def test_package_docstring_example_runs():
    import doctest

    assert doctest.testmod(ft, raise_on_error=True).attempted > 0


def test_every_public_callable_has_a_docstring():
    for name in ft.__all__:
        obj = getattr(ft, name)
        if callable(obj):
            assert obj.__doc__ and len(obj.__doc__) > 20, name
    for cls in (ft.Camera, ft.TriangulationResult, ft.TriangulationBatch, ft.SyntheticInstance):
        for attr, value in vars(cls).items():
            if isinstance(value, property):
                assert value.__doc__, f"{cls.__name__}.{attr}"


# ---------------------------------------------------------------------------------------------
# Camera


def test_camera_attributes(fisheye):
    assert fisheye.K.shape == (3, 3) and fisheye.K.dtype == np.float64
    np.testing.assert_array_equal(fisheye.D, [-0.05, 0.01, 0.001, -0.002])
    assert fisheye.xi == 1.3
    R = fisheye.R
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-15)
    np.testing.assert_allclose(fisheye.rvec, [0.1, -0.2, 0.3], atol=1e-15)
    np.testing.assert_array_equal(fisheye.t, [1.0, 2.0, -0.5])
    np.testing.assert_allclose(fisheye.center, -R.T @ fisheye.t, atol=1e-15)
    assert fisheye.imageSize == (0, 0)
    assert fisheye.maxRayAngle() == pytest.approx(np.arccos(-1 / 1.3))
    # Attributes are copies: changing one does not change the camera.
    K = fisheye.K
    K[0, 0] = 1.0
    assert fisheye.K[0, 0] == 310.0
    with pytest.raises(AttributeError):
        fisheye.xi = 0.0  # type: ignore[misc]


def test_camera_defaults_and_matrix_rotation():
    cam = ft.Camera()
    np.testing.assert_array_equal(cam.K, np.eye(3))
    np.testing.assert_array_equal(cam.R, np.eye(3))
    assert cam.xi == 0.0 and cam.imageSize == (0, 0)
    R = random_rotation(np.random.default_rng(1))
    cam = ft.Camera(np.diag([200.0, 210.0, 1.0]), None, 0.7, R, np.ones(3), (640, 480))
    np.testing.assert_array_equal(cam.R, R)
    assert cam.imageSize == (640, 480)
    assert ft.Camera(K=np.eye(3), D=[]) == ft.Camera(K=np.eye(3))


def test_camera_repr_is_readable(fisheye):
    text = repr(fisheye)
    assert text.startswith("fisheyetri.Camera(") and "xi=1.3" in text and "fx=310" in text
    assert "imageSize" not in text
    assert "imageSize=(640, 480)" in repr(ft.Camera(imageSize=(640, 480)))


def test_camera_pickle_and_copy_round_trip(fisheye):
    for cam in (fisheye, ft.Camera(K=np.eye(3), imageSize=(10, 20))):
        for proto in range(2, pickle.HIGHEST_PROTOCOL + 1):
            back = pickle.loads(pickle.dumps(cam, protocol=proto))
            assert back == cam and back is not cam
            np.testing.assert_array_equal(back.R, cam.R)  # bit for bit, no Rodrigues round trip
        assert copy.copy(cam) == cam and copy.deepcopy(cam) == cam
    assert fisheye != ft.Camera()
    assert fisheye != "a camera"


# ---------------------------------------------------------------------------------------------
# projectPoints / liftPoints


@pytest.mark.reference("cv2")
@pytest.mark.parametrize("xi", [0.0, 0.4, 1.0, 1.3, 2.0])
def test_project_points_matches_cv2_omnidir(xi, rng):
    cv2 = pytest.importorskip("cv2")
    if not hasattr(cv2, "omnidir"):
        pytest.skip("cv2 without the contrib omnidir module")
    K = np.array([[320.0, 2.5, 640.0], [0.0, 300.0, 480.0], [0.0, 0.0, 1.0]])
    D = np.array([-0.08, 0.012, 0.0015, -0.001])
    R = random_rotation(rng)
    t = rng.normal(size=3)
    cam = ft.Camera(K=K, D=D, xi=xi, R=R, t=t)
    # Stay where the distortion does not fold: normalized radius up to about 1.2.
    max_angle = min(cam.maxRayAngle() - 0.05, np.deg2rad(60 + 30 * xi))
    X = imageable_points(cam, rng, 400, max_angle)
    uv, status = ft.projectPoints(X, cam, return_status=True)
    assert np.all(status == ft.LIFT_OK)
    rvec = cam.rvec.reshape(3, 1)
    ref, _ = cv2.omnidir.projectPoints(X.reshape(-1, 1, 3), rvec, t.reshape(3, 1), K, xi, D.reshape(1, 4))
    np.testing.assert_allclose(uv, ref.reshape(-1, 2), rtol=0, atol=1e-9)


@pytest.mark.parametrize("xi", [0.0, 0.5, 1.0, 1.5, 2.0])
def test_lift_inverts_project(xi, rng, fisheye):
    K = fisheye.K
    cam = ft.Camera(K=K, D=[-0.03, 0.004, 0.0005, -0.0007], xi=xi, R=random_rotation(rng), t=rng.normal(size=3))
    X = imageable_points(cam, rng, 300, cam.maxRayAngle() - 0.05)
    uv, status = ft.projectPoints(X, cam, return_status=True)
    ok = status == ft.LIFT_OK
    assert ok.mean() > 0.95
    b, lift_status = ft.liftPoints(uv[ok], cam, return_status=True)
    assert np.all(lift_status == ft.LIFT_OK)
    X_cam = (cam.R @ X[ok].T).T + cam.t
    np.testing.assert_allclose(b, X_cam / np.linalg.norm(X_cam, axis=1, keepdims=True), rtol=0, atol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(b, axis=1), 1.0, atol=1e-15)
    if xi > 1.0:
        assert np.any(b[:, 2] < 0), "the back hemisphere is covered"


def test_project_and_lift_report_status_not_exceptions(fisheye):
    # Beyond arccos(-1/xi) (straight behind the camera) the model cannot image a point.
    behind = fisheye.R.T @ (np.array([0.0, 0.0, -5.0]) - fisheye.t)
    uv, status = ft.projectPoints(np.array([behind, [np.nan, 0, 1]]), fisheye, return_status=True)
    assert np.all(np.isnan(uv)) and list(status) == [ft.LIFT_OUTSIDE_MODEL, ft.LIFT_NOT_FINITE]
    far = np.array([[1e7, 1e7], [np.nan, 3.0], [np.inf, 0.0]])
    b, status = ft.liftPoints(far, fisheye, return_status=True)
    assert np.all(np.isnan(b))
    assert status[0] in (ft.LIFT_OUTSIDE_MODEL, ft.LIFT_NOT_CONVERGED)
    assert list(status[1:]) == [ft.LIFT_NOT_FINITE, ft.LIFT_NOT_FINITE]
    sized = ft.Camera(K=fisheye.K, xi=0.5, imageSize=(100, 100))
    b, status = ft.liftPoints([[50.0, 50.0], [150.0, 50.0]], sized, return_status=True)
    assert list(status) == [ft.LIFT_OK, ft.LIFT_OUTSIDE_IMAGE] and np.isnan(b[1]).all()
    assert ft.liftPoints(np.zeros((0, 2)), fisheye).shape == (0, 3)
    assert ft.projectPoints(np.zeros((0, 3)), fisheye).shape == (0, 2)


def test_input_layouts_give_identical_results(fisheye, rng):
    X = imageable_points(fisheye, rng, 50, 1.5)
    ref = ft.projectPoints(X, fisheye)
    ro = X.copy()
    ro.setflags(write=False)
    for variant in (np.asfortranarray(X), ro, X.reshape(-1, 1, 3), X.reshape(1, -1, 3), X.tolist(), np.repeat(X, 2, axis=0)[::2]):
        np.testing.assert_array_equal(ft.projectPoints(variant, fisheye), ref)
    X32 = X.astype(np.float32)
    np.testing.assert_array_equal(ft.projectPoints(X32, fisheye), ft.projectPoints(X32.astype(np.float64), fisheye))
    uv = ref
    b = ft.liftPoints(uv, fisheye)
    uv_ro = np.asfortranarray(uv)
    uv_ro.setflags(write=False)
    for variant in (uv_ro, uv.reshape(-1, 1, 2), uv.tolist()):
        np.testing.assert_array_equal(ft.liftPoints(variant, fisheye), b)
    uv32 = uv.astype(np.float32)
    np.testing.assert_array_equal(ft.liftPoints(uv32, fisheye), ft.liftPoints(uv32.astype(np.float64), fisheye))
    np.testing.assert_array_equal(ft.liftPoints(np.asfortranarray(uv32), fisheye), ft.liftPoints(uv32, fisheye))
    assert ft.projectPoints(X, fisheye).flags.c_contiguous


# ---------------------------------------------------------------------------------------------
# triangulate


def instances(count, **settings):
    return [ft.makeSyntheticInstance(index=k, **settings) for k in range(count)]


@pytest.mark.parametrize("xi,angle", [(0.0, 60.0), (0.5, 90.0), (1.0, 100.0), (1.8, 120.0)])
@pytest.mark.parametrize("method", [ft.METHOD_ALGEBRAIC, ft.METHOD_LOCAL])
def test_noise_free_instances_are_recovered(xi, angle, method):
    for inst in instances(10, numCameras=3, xi=xi, maxRayAngleDeg=angle, seed=7):
        res = ft.triangulate(inst.cameras, inst.imagePoints, method=method)
        assert res.status == ft.STATUS_OK and res.method == method
        assert np.linalg.norm(res.point - inst.point) <= 1e-9 * max(1.0, np.linalg.norm(inst.point))
        assert res.cost == pytest.approx(1.0, abs=1e-12)
        assert 0.0 <= res.residual < 1e-18
        np.testing.assert_allclose(res.reprojectionErrors, 0.0, atol=1e-6)


def test_algebraic_matches_numpy_reference():
    for inst in instances(20, numCameras=5, imageNoise=2.0, calibrationError=1.0, seed=11):
        res = ft.triangulate(inst.cameras, inst.imagePoints, method=ft.METHOD_ALGEBRAIC)
        assert res.status == ft.STATUS_OK and res.iterations == 0
        ref = algebraic_reference(inst.cameras, inst.imagePoints)
        assert np.linalg.norm(res.point - ref) <= 1e-9 * np.linalg.norm(ref)


def test_local_cost_is_at_least_algebraic_and_matches_numpy():
    # loc.cost >= alg.cost holds by construction (LOCAL starts at the algebraic point and never
    # returns a worse one); what can fail: LOCAL reaches the optimum that AUTO certifies global.
    reached = certified = 0
    for inst in instances(30, numCameras=4, imageNoise=3.0, calibrationError=2.0, seed=5):
        alg = ft.triangulate(inst.cameras, inst.imagePoints, method=ft.METHOD_ALGEBRAIC)
        loc = ft.triangulate(inst.cameras, inst.imagePoints, method=ft.METHOD_LOCAL)
        assert loc.status == ft.STATUS_OK and loc.method == ft.METHOD_LOCAL and loc.iterations > 0
        assert loc.cost >= alg.cost - 1e-15
        auto = ft.triangulate(inst.cameras, inst.imagePoints, method=ft.METHOD_AUTO)
        if auto.exact:
            certified += 1
            reached += loc.residual <= auto.residual * (1 + 1e-9) + 1e-15
            assert alg.residual > auto.residual * (1 + 1e-6)  # so reaching it takes LOCAL's work
        g, theta = cost_reference(inst.cameras, inst.imagePoints, loc.point)
        assert loc.cost == pytest.approx(g, abs=1e-12)
        assert loc.residual == pytest.approx(1.0 - g, abs=1e-12)
        np.testing.assert_allclose(loc.angularErrors, theta, atol=1e-12)
        uv = np.array([ft.projectPoints(loc.point[None], c)[0] for c in inst.cameras])
        np.testing.assert_allclose(loc.reprojectionErrors, np.linalg.norm(uv - inst.imagePoints, axis=1), atol=1e-9)
        assert np.isnan(loc.bound) and np.isnan(loc.gap) and not loc.exact
    assert certified >= 29 and reached == certified, f"LOCAL reached {reached} of {certified} certified optima"


def test_result_shapes_repr_and_pickle():
    inst = ft.makeSyntheticInstance(numCameras=4, imageNoise=1.0, seed=3)
    res = ft.triangulate(inst.cameras, inst.imagePoints)
    assert res.point.shape == (3,)
    for arr, dtype in ((res.angularErrors, np.float64), (res.reprojectionErrors, np.float64), (res.viewStatus, np.int32)):
        assert arr.shape == (4,) and arr.dtype == dtype
    text = repr(res)
    assert text.startswith("fisheyetri.TriangulationResult(status=OK, method=AUTO, point=[")
    back = pickle.loads(pickle.dumps(res))
    for name in ("point", "status", "method", "cost", "residual", "bound", "residualLowerBound", "gap", "exact",
                 "iterations", "angularErrors", "reprojectionErrors", "viewStatus"):
        np.testing.assert_array_equal(getattr(back, name), getattr(res, name), err_msg=name)
    assert repr(copy.deepcopy(res)) == text


def test_input_layouts_for_triangulate():
    inst = ft.makeSyntheticInstance(numCameras=3, imageNoise=1.0, seed=9)
    uv = inst.imagePoints
    ref = ft.triangulate(inst.cameras, uv)
    ro = uv.copy()
    ro.setflags(write=False)
    for variant in (np.asfortranarray(uv), ro, uv.reshape(3, 1, 2), uv.tolist()):
        np.testing.assert_array_equal(ft.triangulate(tuple(inst.cameras), variant).point, ref.point)
    uv32 = uv.astype(np.float32)
    np.testing.assert_array_equal(
        ft.triangulate(inst.cameras, uv32).point, ft.triangulate(inst.cameras, uv32.astype(np.float64)).point
    )


def test_outside_valid_region_is_a_status():
    inst = ft.makeSyntheticInstance(numCameras=3, seed=4)
    cams = inst.cameras
    sized = ft.Camera(K=cams[0].K, xi=cams[0].xi, R=cams[0].R, t=cams[0].t, imageSize=(100, 100))
    uv = inst.imagePoints.copy()
    uv[0] = [5000.0, 5000.0]
    res = ft.triangulate([sized, cams[1], cams[2]], uv)
    assert res.status == ft.STATUS_OUTSIDE_VALID_REGION
    assert res.viewStatus[0] == ft.LIFT_OUTSIDE_IMAGE and list(res.viewStatus[1:]) == [ft.LIFT_OK, ft.LIFT_OK]
    assert np.all(np.isnan(res.point))


def test_parallel_rays_are_degenerate():
    cam1 = ft.Camera(K=np.diag([300.0, 300.0, 1.0]), t=[0.0, 0.0, 0.0])
    cam2 = ft.Camera(K=np.diag([300.0, 300.0, 1.0]), t=[-1.0, 0.0, 0.0])
    res = ft.triangulate([cam1, cam2], [[0.0, 0.0], [0.0, 0.0]])
    assert res.status == ft.STATUS_DEGENERATE


# ---------------------------------------------------------------------------------------------
# METHOD_SDP

SDP_SETTINGS = dict(sdpSparse=False, certRelTol=1e-6, certAbsTol=1e-14, sdpMaxIterations=100)


def test_sdp_settings_reach_the_solver_and_its_report_is_complete():
    """METHOD_SDP with explicit settings runs the embedded solver, which reports a solved relaxation.
    (Without a method, AUTO certifies this point by its Lagrangian certificate and the solver's
    status is NOT_RUN: the report would say nothing about the settings.)"""
    inst = ft.makeSyntheticInstance(numCameras=3, imageNoise=1.0, seed=2)
    res = ft.triangulate(inst.cameras, inst.imagePoints, method=ft.METHOD_SDP, **SDP_SETTINGS)
    assert res.method == ft.METHOD_SDP and res.status == ft.STATUS_OK and res.exact
    info = res.solver
    assert isinstance(info, ft.SolverInfo)
    assert info.statusName in ("SOLVED", "SOLVED_INACCURATE"), info.statusName
    assert 0 < info.iterations <= SDP_SETTINGS["sdpMaxIterations"]
    assert info.solveTime > 0.0
    # Solved to triangulate's solver tolerance (1e-8) or the inaccurate level (1e-6) at worst.
    assert max(info.primalResidual, info.dualResidual, info.gap) <= 1e-6
    p, d = info.primalObjective, info.dualObjective
    assert abs(p - d) <= 1e-6 * (1.0 + abs(p) + abs(d))  # the solver's relative gap (sdp.hpp)
    # The Theorem 2 test used certRelTol = 1e-6 (tighter than the default 1e-5).
    assert 0.0 <= res.gap <= max(SDP_SETTINGS["certRelTol"] * res.residual, SDP_SETTINGS["certAbsTol"])
    back = pickle.loads(pickle.dumps(res))
    for name in ("status", "statusName", "iterations", "primalObjective", "dualObjective", "primalResidual",
                 "dualResidual", "gap", "solveTime"):
        assert getattr(back.solver, name) == getattr(info, name), name
    # The iteration cap reaches the solver: one iteration cannot solve the relaxation.
    capped = ft.triangulate(inst.cameras, inst.imagePoints, method=ft.METHOD_SDP, **{**SDP_SETTINGS, "sdpMaxIterations": 1})
    assert capped.solver.iterations <= 1 and capped.solver.statusName != "SOLVED" and not capped.exact
    auto = ft.triangulate(inst.cameras, inst.imagePoints)
    assert auto.method == ft.METHOD_AUTO and auto.certifiedBy == 1 and auto.solver.statusName == "NOT_RUN"
    with pytest.raises(ft.error, match="sdpMaxIterations"):
        ft.triangulate(inst.cameras, inst.imagePoints, method=ft.METHOD_SDP, sdpMaxIterations=0)


@pytest.mark.parametrize("sparse", [False, True])
def test_sdp_bounds_are_consistent_and_certify_the_noisy_protocol(sparse):
    certified = 0
    count = 20
    for inst in instances(count, numCameras=4, imageNoise=2.0, seed=13):
        res = ft.triangulate(inst.cameras, inst.imagePoints, method=ft.METHOD_SDP, sdpSparse=sparse)
        assert res.method == ft.METHOD_SDP
        assert res.status in (ft.STATUS_OK, ft.STATUS_NOT_CERTIFIED)
        assert res.exact == (res.status == ft.STATUS_OK)
        certified += res.exact
        if res.exact:
            assert np.isfinite(res.bound)
            assert 0.0 <= res.gap <= max(1e-5 * res.residual, 1e-14)  # the default certRelTol, certAbsTol
        if np.isfinite(res.bound):
            assert res.bound >= res.cost - 1e-8  # a certified upper bound on g
            assert res.gap == res.residual - res.residualLowerBound
        batch = ft.triangulatePoints(inst.cameras, inst.imagePoints[None], method=ft.METHOD_SDP, sdpSparse=sparse)
        np.testing.assert_array_equal(batch.points[0], res.point)
        assert batch.exact[0] == res.exact
    # Measured 20/20 for both (seeded). The C++ protocol test's floor for this cell (n = 4,
    # eta_IN = 2 px) is 99.5%: one miss in 20 is allowed, two would be a 0.5% event at that rate.
    assert certified >= count - 1, f"{certified}/{count} certified"


# ---------------------------------------------------------------------------------------------
# triangulatePoints


def make_tracks(rng, P=40):
    inst = ft.makeSyntheticInstance(numCameras=5, seed=21, sceneRadius=10.0, maxRayAngleDeg=80.0)
    cams = inst.cameras
    X = inst.point + rng.normal(scale=0.5, size=(P, 3))
    tracks = np.stack([ft.projectPoints(X, c) for c in cams], axis=1) + rng.uniform(-1, 1, (P, len(cams), 2))
    hidden = rng.random((P, len(cams))) < 0.3
    tracks[hidden] = np.nan
    tracks[0, 1:] = np.nan  # seen once: degenerate
    tracks[1, :] = np.nan  # seen nowhere
    return cams, tracks


@pytest.mark.parametrize("method", [ft.METHOD_ALGEBRAIC, ft.METHOD_LOCAL])
def test_batch_equals_single_point_results(method, rng):
    cams, tracks = make_tracks(rng)
    batch = ft.triangulatePoints(cams, tracks, method=method)
    P, V = tracks.shape[:2]
    assert len(batch) == P
    assert batch.points.shape == (P, 3) and batch.status.shape == (P,) and batch.exact.dtype == np.bool_
    assert batch.viewStatus.shape == (P, V) and batch.angularErrors.shape == (P, V)
    for p in range(P):
        seen = ~np.isnan(tracks[p]).any(axis=1)
        if seen.sum() < 2:
            assert batch.status[p] == ft.STATUS_DEGENERATE and np.isnan(batch.points[p]).all()
            continue
        single = ft.triangulate([c for c, s in zip(cams, seen) if s], tracks[p][seen], method=method)
        np.testing.assert_array_equal(batch.points[p], single.point)
        assert batch.status[p] == single.status and batch.iterations[p] == single.iterations
        np.testing.assert_array_equal(batch.cost[p], single.cost)
        np.testing.assert_array_equal(batch.residual[p], single.residual)
        np.testing.assert_array_equal(batch.angularErrors[p][seen], single.angularErrors)
        assert np.isnan(batch.angularErrors[p][~seen]).all()
        assert np.all(batch.viewStatus[p][~seen] == ft.LIFT_NOT_OBSERVED)
        np.testing.assert_array_equal(batch[p].point, single.point)
    assert [r.status for r in batch] == list(batch.status)
    assert np.isnan(batch.bound).all() and np.isnan(batch.gap).all() and not batch.exact.any()


def test_batch_layouts_pickle_and_empty(rng):
    cams, tracks = make_tracks(rng, P=600)  # more than one chunk of 256 tracks
    ref = ft.triangulatePoints(cams, tracks)
    np.testing.assert_array_equal(ft.triangulatePoints(cams, tracks[300:]).points, ref.points[300:])
    ro = np.asfortranarray(tracks)
    ro.setflags(write=False)
    np.testing.assert_array_equal(ft.triangulatePoints(cams, ro).points, ref.points)
    np.testing.assert_array_equal(
        ft.triangulatePoints(cams, tracks.astype(np.float32)).points,
        ft.triangulatePoints(cams, tracks.astype(np.float32).astype(np.float64)).points,
    )
    back = pickle.loads(pickle.dumps(ref))
    for name in ("points", "status", "cost", "residual", "bound", "gap", "exact", "viewStatus", "angularErrors"):
        np.testing.assert_array_equal(getattr(back, name), getattr(ref, name), err_msg=name)
    assert repr(back) == repr(ref) and repr(ref).startswith("fisheyetri.TriangulationBatch(tracks=600, views=5")
    empty = ft.triangulatePoints(cams, np.zeros((0, len(cams), 2)))
    assert len(empty) == 0 and empty.points.shape == (0, 3) and empty.viewStatus.shape == (0, len(cams))
    with pytest.raises(IndexError):
        ref[600]
    np.testing.assert_array_equal(ref[-1].point, ref.points[-1])


def test_gil_is_released_during_computation(rng):
    # triangulatePoints runs chunks of tracks without the GIL: the batch grows until one call lasts
    # 0.2 s, and a spinning Python thread must keep running during it (while the GIL is held it
    # cannot, for the whole call).
    cams, base = make_tracks(rng, P=40)

    def batch(reps):
        tracks = np.concatenate([base] * reps)
        return lambda: ft.triangulatePoints(cams, tracks)

    stall, during, elapsed, reps = spin_during_long_call(batch, 100, 40000)
    print(f"GIL: the other thread ran {during} times during a {elapsed:.3f} s batch of {40 * reps} tracks, "
          f"stopped {stall:.3f} s at most")
    assert stall < 0.5 * elapsed, f"the other thread could not run for {stall:.3f} s of a {elapsed:.3f} s batch"


def test_gil_is_released_during_an_observation_batch(rng):
    # triangulateObservations releases the GIL for the whole list (and takes it back between
    # chunks only for Ctrl-C and progress): the same probe on the long format of the same tracks.
    cams, base = make_tracks(rng, P=40)

    def observations(reps):
        tracks = np.concatenate([base] * reps)
        p, v = np.nonzero(np.all(np.isfinite(tracks), axis=2))
        uv = tracks[p, v]
        return lambda: ft.triangulateObservations(cams, p, v.astype(np.int32), uv)

    stall, during, elapsed, reps = spin_during_long_call(observations, 100, 40000)
    print(f"GIL: the other thread ran {during} times during a {elapsed:.3f} s observation list of {40 * reps} points, "
          f"stopped {stall:.3f} s at most")
    assert stall < 0.5 * elapsed, f"the other thread could not run for {stall:.3f} s of a {elapsed:.3f} s call"


# ---------------------------------------------------------------------------------------------
# makeSyntheticInstance


def test_synthetic_instance_contents():
    inst = ft.makeSyntheticInstance(numCameras=4, imageNoise=1.0, calibrationError=0.0, seed=2014, index=0)
    assert inst.point.shape == (3,) and len(inst.cameras) == 4 and len(inst.trueCameras) == 4
    assert inst.imagePoints.shape == (4, 2) and inst.trueImagePoints.shape == (4, 2)
    assert np.all(np.abs(inst.imagePoints - inst.trueImagePoints) <= 1.0)
    for est, true in zip(inst.cameras, inst.trueCameras):  # no calibration error: equal up to round-off
        for name in ("K", "D", "xi", "R", "t"):
            np.testing.assert_allclose(getattr(est, name), getattr(true, name), rtol=1e-12, atol=1e-12)
    for cam, uv in zip(inst.trueCameras, inst.trueImagePoints):
        np.testing.assert_allclose(ft.projectPoints(inst.point[None], cam)[0], uv, atol=1e-9)
    again = ft.makeSyntheticInstance(numCameras=4, imageNoise=1.0, seed=2014, index=0)
    np.testing.assert_array_equal(again.imagePoints, inst.imagePoints)
    other = ft.makeSyntheticInstance(numCameras=4, imageNoise=1.0, seed=2014, index=1)
    assert not np.array_equal(other.point, inst.point)
    back = pickle.loads(pickle.dumps(inst))
    np.testing.assert_array_equal(back.point, inst.point)
    np.testing.assert_array_equal(back.imagePoints, inst.imagePoints)
    assert back.cameras == inst.cameras and back.trueCameras == inst.trueCameras
    assert "SyntheticInstance(point=" in repr(inst)
    K = np.array([[500.0, 0, 320], [0, 500, 240], [0, 0, 1]])
    custom = ft.makeSyntheticInstance(K=K, xi=0.0, calibrationError=5.0, rotationPerturbation=ft.ROTATION_ANGLES,
                                      outlier=True, seed=2**64 - 1)
    np.testing.assert_array_equal(custom.trueCameras[0].K, K)
    assert custom.cameras[0] != custom.trueCameras[0]


# ---------------------------------------------------------------------------------------------
# misuse: fisheyetri.error naming the argument, never a crash

K0 = np.diag([300.0, 300.0, 1.0])
C1 = ft.Camera(K=K0)
C2 = ft.Camera(K=K0, t=[-1.0, 0.0, 0.0])
UV = np.array([[10.0, 0.0], [-20.0, 0.0]])

KALIBR_RIG = str(HERE.parent / "data" / "kalibr_ds_rig.yaml")

BAD_CALLS = {
    "K shape": (lambda: ft.Camera(K=np.eye(2)), "K"),
    "K strings": (lambda: ft.Camera(K=[["a"] * 3] * 3), "K"),
    "K ragged": (lambda: ft.Camera(K=[[1, 0], [0, 1, 0]]), "K"),
    "K complex": (lambda: ft.Camera(K=np.eye(3) * 1j), "K"),
    "K bottom row": (lambda: ft.Camera(K=np.ones((3, 3))), "K"),
    "K fx <= 0": (lambda: ft.Camera(K=np.diag([-1.0, 1.0, 1.0])), "fx"),
    "K nan": (lambda: ft.Camera(K=np.diag([np.nan, 1.0, 1.0])), "K"),
    "D length": (lambda: ft.Camera(K=K0, D=[0.1, 0.2]), "D"),
    "D nan": (lambda: ft.Camera(K=K0, D=[np.nan, 0, 0, 0]), "D"),
    "xi negative": (lambda: ft.Camera(K=K0, xi=-0.1), "xi"),
    "xi nan": (lambda: ft.Camera(K=K0, xi=float("nan")), "xi"),
    "xi string": (lambda: ft.Camera(K=K0, xi="1"), "xi"),
    "R not a rotation": (lambda: ft.Camera(K=K0, R=np.diag([1.0, 1.0, -1.0])), "R"),
    "R scaled": (lambda: ft.Camera(K=K0, R=2 * np.eye(3)), "R"),
    "R shape": (lambda: ft.Camera(K=K0, R=np.zeros(4)), "R"),
    "R nan rvec": (lambda: ft.Camera(K=K0, R=[np.nan, 0, 0]), "R"),
    "t shape": (lambda: ft.Camera(K=K0, t=[1.0, 2.0]), "t"),
    "imageSize": (lambda: ft.Camera(K=K0, imageSize=(640,)), "imageSize"),
    "imageSize negative": (lambda: ft.Camera(K=K0, imageSize=(-1, 10)), "imageSize"),
    "imageSize float": (lambda: ft.Camera(K=K0, imageSize=(1.5, 10)), "imageSize"),
    "project shape": (lambda: ft.projectPoints(np.zeros((4, 2)), C1), "objectPoints"),
    "project 1d": (lambda: ft.projectPoints(np.zeros(3), C1), "objectPoints"),
    "project None": (lambda: ft.projectPoints(None, C1), "objectPoints"),
    "project camera": (lambda: ft.projectPoints(np.zeros((1, 3)), "cam"), "camera"),
    "lift shape": (lambda: ft.liftPoints(np.zeros((4, 3)), C1), "imagePoints"),
    "lift (N, 2, 1)": (lambda: ft.liftPoints(np.zeros((4, 2, 1)), C1), "imagePoints"),
    "lift object dtype": (lambda: ft.liftPoints(np.array([[C1, C1]], dtype=object), C1), "imagePoints"),
    "triangulate one view": (lambda: ft.triangulate([C1], UV[:1]), "cameras"),
    "triangulate no views": (lambda: ft.triangulate([], np.zeros((0, 2))), "cameras"),
    "triangulate camera not list": (lambda: ft.triangulate(C1, UV), "cameras"),
    "triangulate bad element": (lambda: ft.triangulate([C1, "x"], UV), "cameras[1]"),
    "triangulate count": (lambda: ft.triangulate([C1, C2], np.zeros((3, 2))), "imagePoints"),
    "triangulate shape": (lambda: ft.triangulate([C1, C2], np.zeros((2, 3))), "imagePoints"),
    "triangulate nan pixel": (lambda: ft.triangulate([C1, C2], [[0.0, 0.0], [np.nan, 0.0]]), "imagePoints[1]"),
    "triangulate inf pixel": (lambda: ft.triangulate([C1, C2], [[np.inf, 0.0], [0.0, 0.0]]), "imagePoints[0]"),
    "triangulate method": (lambda: ft.triangulate([C1, C2], UV, method=17), "method"),
    "triangulate method type": (lambda: ft.triangulate([C1, C2], UV, method="LOCAL"), "method"),
    "triangulate method float": (lambda: ft.triangulate([C1, C2], UV, method=1.0), "method"),
    "triangulate minDistanceRel": (lambda: ft.triangulate([C1, C2], UV, minDistanceRel=-1.0), "minDistanceRel"),
    "triangulate maxDistanceRel": (lambda: ft.triangulate([C1, C2], UV, maxDistanceRel=float("inf")), "maxDistanceRel"),
    "triangulate iterations": (lambda: ft.triangulate([C1, C2], UV, localMaxIterations=0), "localMaxIterations"),
    "triangulate xtol": (lambda: ft.triangulate([C1, C2], UV, localXtolRel=0.0), "localXtolRel"),
    "triangulate unknown keyword": (lambda: ft.triangulate([C1, C2], UV, mehtod=1), "mehtod"),
    "triangulate positional setting": (lambda: ft.triangulatePoints([C1, C2], np.zeros((1, 2, 2)), foo=1), "foo"),
    "return_status string": (lambda: ft.liftPoints(UV, C1, return_status="yes"), "return_status"),
    "synthetic outlier": (lambda: ft.makeSyntheticInstance(outlier=2), "outlier"),
    "batch shape": (lambda: ft.triangulatePoints([C1, C2], UV), "imagePoints"),
    "batch views": (lambda: ft.triangulatePoints([C1, C2], np.zeros((4, 3, 2))), "imagePoints"),
    "batch one camera": (lambda: ft.triangulatePoints([C1], np.zeros((4, 1, 2))), "cameras"),
    "batch method": (lambda: ft.triangulatePoints([C1, C2], np.zeros((4, 2, 2)), method=-1), "method"),
    "synthetic cameras": (lambda: ft.makeSyntheticInstance(numCameras=1), "numCameras"),
    "synthetic noise": (lambda: ft.makeSyntheticInstance(imageNoise=-1.0), "imageNoise"),
    "synthetic calibration": (lambda: ft.makeSyntheticInstance(calibrationError=100.0), "calibrationError"),
    "synthetic xi": (lambda: ft.makeSyntheticInstance(xi=-1.0), "xi"),
    "synthetic K": (lambda: ft.makeSyntheticInstance(K=np.eye(2)), "K"),
    "synthetic K values": (lambda: ft.makeSyntheticInstance(K=np.zeros((3, 3))), "fx"),
    "synthetic rotation": (lambda: ft.makeSyntheticInstance(rotationPerturbation=5), "rotationPerturbation"),
    "synthetic seed": (lambda: ft.makeSyntheticInstance(seed=-1), "seed"),
    "synthetic index": (lambda: ft.makeSyntheticInstance(index=2**64), "index"),
    "synthetic angle": (lambda: ft.makeSyntheticInstance(maxRayAngleDeg=200.0), "maxRayAngleDeg"),
    "statusToString": (lambda: ft.statusToString("OK"), "status"),
    "kalibr worldFrame type": (lambda: ft.readKalibrCamchain(KALIBR_RIG, worldFrame=0), "worldFrame"),
    "readCameras format type": (lambda: ft.readCameras(KALIBR_RIG, 3), "format"),
    "observations progress": (lambda: ft.triangulateObservations([C1, C2], [0, 0], [0, 1], UV, progress=1),
                              "progress"),
    "observations rows": (lambda: ft.triangulateObservations([C1, C2], [0, 0], [0, 1, 1], UV), "camera indices"),
}


@pytest.mark.parametrize("case", sorted(BAD_CALLS))
def test_bad_input_raises_error_naming_the_argument(case):
    call, name = BAD_CALLS[case]
    with pytest.raises(ft.error) as info:
        call()
    e = info.value
    assert name in e.err, f"{case}: {e.err!r} does not name {name!r}"
    assert e.err in str(e) and isinstance(e.code, int) and e.code == -5  # cv::Error::StsBadArg


def test_error_carries_the_cpp_fields():
    with pytest.raises(ft.error) as info:
        ft.triangulate([C1, C2], np.zeros((3, 2)))
    e = info.value
    # str(e) is the clean message, one line; the full C++ text (version, location) stays in e.what / e.msg.
    assert str(e) == e.err.strip() and "\n" not in str(e) and not str(e).startswith("OpenCV(")
    assert "OpenCV(" not in str(e) and "in function" not in str(e) and ".cpp" not in str(e)
    assert e.what.startswith("OpenCV(") and "Bad argument" in e.what and e.err in e.what and e.msg == e.what
    assert e.func and e.file.endswith(".cpp") and e.line > 0
    assert isinstance(e, Exception) and type(e).__mro__[1] is Exception  # the base class is unchanged


def test_long_batch_is_interruptible(rng):
    import _thread

    cams, tracks = make_tracks(rng, P=40)
    # 10000 tracks of METHOD_SDP: about 35 s of work. (100000 tracks of METHOD_AUTO, this test's
    # batch until 2026-12-22, now end in 0.21 s, before the interrupt at 0.2 s.)
    tracks = np.concatenate([tracks] * 250)
    timer = threading.Timer(0.2, _thread.interrupt_main)
    timer.start()
    start = time.perf_counter()
    try:
        with pytest.raises(KeyboardInterrupt):
            ft.triangulatePoints(cams, tracks, method=ft.METHOD_SDP)
    finally:
        timer.cancel()
    assert time.perf_counter() - start < 2.0


def test_concurrent_calls_agree(rng):
    from concurrent.futures import ThreadPoolExecutor

    cams, tracks = make_tracks(rng, P=30)
    ref = ft.triangulatePoints(cams, tracks)
    with ThreadPoolExecutor(max_workers=4) as pool:
        outs = list(pool.map(lambda _: ft.triangulatePoints(cams, tracks), range(8)))
    for out in outs:
        np.testing.assert_array_equal(out.points, ref.points)


def test_error_is_catchable_as_exception_and_pickles():
    with pytest.raises(Exception) as info:
        ft.Camera(K=K0, xi=-1.0)
    assert type(info.value) is ft.error
    assert "xi" in str(pickle.loads(pickle.dumps(info.value)))


def test_bad_inputs_do_not_crash_the_interpreter():
    """Every misuse above, in a child interpreter: it must exit normally."""
    script = (
        "import sys; sys.path[:0] = {path!r}\n"
        "import test_bindings as t, fisheyetri as ft\n"
        "n = 0\n"
        "for case, (call, name) in t.BAD_CALLS.items():\n"
        "    try:\n"
        "        call()\n"
        "    except ft.error:\n"
        "        n += 1\n"
        "print(n)\n"
    ).format(path=[str(HERE)])
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    assert int(out.stdout.strip()) == len(BAD_CALLS)


# ---------------------------------------------------------------------------------------------
# type stubs


def mypy_env():
    """The environment for mypy: an installed package is found in site-packages (PEP 561); one on
    PYTHONPATH (a plain CMake build) through MYPYPATH, which must not name site-packages."""
    env = dict(os.environ)
    where = Path(ft.__file__).resolve().parent.parent
    installed = {Path(sysconfig.get_paths()[k]).resolve() for k in ("purelib", "platlib")}
    if where not in installed:
        env["MYPYPATH"] = str(where)
    return env


def run_mypy(path):
    pytest.importorskip("mypy")
    pytest.importorskip("typing_extensions")
    env = mypy_env()
    return subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--no-incremental", "--cache-dir", os.devnull,
         "--python-executable", sys.executable, str(path)],
        capture_output=True, text=True, env=env, timeout=600,
    )


@pytest.mark.reference("mypy")
def test_stub_accepts_typed_usage():
    out = run_mypy(HERE / "typed_usage.py")
    assert out.returncode == 0, out.stdout + out.stderr


@pytest.mark.reference("mypy")
def test_stub_rejects_misuse():
    out = run_mypy(HERE / "typed_misuse.py")
    expected = [i + 1 for i, line in enumerate((HERE / "typed_misuse.py").read_text().splitlines()) if "# E:" in line]
    flagged = {int(line.split(":")[1]) for line in out.stdout.splitlines() if ": error:" in line}
    assert out.returncode == 1 and set(expected) <= flagged, out.stdout


@pytest.mark.reference("mypy")
def test_stubtest_agrees_with_the_runtime():
    pytest.importorskip("mypy")
    env = mypy_env()
    out = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "fisheyetri._core",
         "--allowlist", str(HERE / "stubtest_allowlist.txt")],  # an unused allowlist line is an error
        capture_output=True, text=True, env=env, timeout=600,
    )
    assert out.returncode == 0, out.stdout + out.stderr


@pytest.mark.reference("mypy")
def test_stub_lists_the_runtime_names():
    stub = (Path(ft.__file__).resolve().parent / "_core.pyi").read_text()
    for name in ft.__all__:
        assert f"{name}" in stub, name
    import fisheyetri._core as core

    public = {n for n in dir(core) if not n.startswith("_")}
    assert public == {n for n in ft.__all__ if not n.startswith("_")}


def test_auto_is_the_default_and_reports_its_certificate():
    inst = ft.makeSyntheticInstance(numCameras=4, imageNoise=1.0, seed=7, index=3)
    res = ft.triangulate(inst.cameras, inst.imagePoints)
    assert res.method == ft.METHOD_AUTO and res.exact and res.certifiedBy >= 1
    assert res.gap >= 0.0 and res.gap <= 1e-9 * res.residual + 1e-15
    local = ft.triangulate(inst.cameras, inst.imagePoints, method=ft.METHOD_LOCAL)
    assert local.certifiedBy == 0 and not local.exact
    np.testing.assert_allclose(res.point, local.point, rtol=0, atol=1e-7)
    again = pickle.loads(pickle.dumps(res))
    assert again.certifiedBy == res.certifiedBy


def test_batch_with_one_and_two_threads_is_identical():
    inst = ft.makeSyntheticInstance(numCameras=4, imageNoise=1.0, seed=3, index=0)
    rng = np.random.default_rng(0)
    P = 300
    X = inst.point + rng.normal(scale=2.0, size=(P, 3))
    tracks = np.stack([ft.projectPoints(X, c) for c in inst.cameras], axis=1) + rng.uniform(-0.5, 0.5, (P, 4, 2))
    tracks[rng.random((P, 4)) < 0.2] = np.nan
    ft.setNumThreads(1)
    one = ft.triangulatePoints(inst.cameras, tracks)
    ft.setNumThreads(2)
    assert ft.getNumThreads() == 2
    two = ft.triangulatePoints(inst.cameras, tracks)
    ft.setNumThreads(1)
    np.testing.assert_array_equal(one.points, two.points)
    np.testing.assert_array_equal(one.status, two.status)
    np.testing.assert_array_equal(one.exact, two.exact)
