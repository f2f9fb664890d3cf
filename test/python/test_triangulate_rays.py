# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""ft.triangulateRays: the ray-level entry point, equal to triangulate on lifted rays, and its misuse."""

import numpy as np
import pytest

import fisheyetri as ft
from gil_probe import MIN_SECONDS, spin_during_long_call


def world_rays(cameras, pixels):
    """Lift with ft.liftPoints, then to the world frame in the C++ order of operations
    (cv::Matx33d * Vec3d: w_i = R[0][i] b_0 + R[1][i] b_1 + R[2][i] b_2; c = -(R^T t))."""
    centers, bearings = [], []
    for cam, uv in zip(cameras, pixels):
        b = [float(x) for x in ft.liftPoints(np.asarray(uv)[None], cam)[0]]
        R = [[float(x) for x in row] for row in cam.R]
        t = [float(x) for x in cam.t]
        bearings.append([R[0][i] * b[0] + R[1][i] * b[1] + R[2][i] * b[2] for i in range(3)])
        centers.append([-(R[0][i] * t[0] + R[1][i] * t[1] + R[2][i] * t[2]) for i in range(3)])
    return np.array(centers), np.array(bearings)


def same_bits(a, b):
    return np.array_equal(np.asarray(a), np.asarray(b), equal_nan=True)


CASES = [(n, noise, ce, index) for n in (2, 3, 4, 6) for noise, ce in ((0.0, 0.0), (1.0, 0.5)) for index in range(4)]


@pytest.mark.parametrize("method", [ft.METHOD_AUTO, ft.METHOD_ALGEBRAIC, ft.METHOD_LOCAL])
def test_rays_equal_triangulate_bit_for_bit_on_the_protocol(method):
    for n, noise, ce, index in CASES:
        inst = ft.makeSyntheticInstance(numCameras=n, imageNoise=noise, calibrationError=ce, seed=2014, index=index)
        centers, bearings = world_rays(inst.cameras, inst.imagePoints)
        np.testing.assert_array_equal(centers, [c.center for c in inst.cameras])
        by_pixels = ft.triangulate(inst.cameras, inst.imagePoints, method=method)
        by_rays = ft.triangulateRays(centers, bearings, method=method)
        case = (n, noise, ce, index)
        for name in ("status", "method", "exact", "certifiedBy", "iterations"):
            assert getattr(by_rays, name) == getattr(by_pixels, name), (case, name)
        for name in ("point", "cost", "residual", "bound", "residualLowerBound", "gap", "angularErrors"):
            assert same_bits(getattr(by_rays, name), getattr(by_pixels, name)), (case, name)
        np.testing.assert_array_equal(by_rays.viewStatus, np.full(n, ft.LIFT_OK))
        assert by_rays.reprojectionErrors.shape == (n,) and np.all(np.isnan(by_rays.reprojectionErrors))


def test_rays_equal_triangulate_bit_for_bit_with_sdp():
    inst = ft.makeSyntheticInstance(numCameras=3, imageNoise=1.0, calibrationError=0.5, seed=5, index=1)
    centers, bearings = world_rays(inst.cameras, inst.imagePoints)
    by_pixels = ft.triangulate(inst.cameras, inst.imagePoints, method=ft.METHOD_SDP)
    by_rays = ft.triangulateRays(centers, bearings, method=ft.METHOD_SDP)
    assert by_rays.status == by_pixels.status == ft.STATUS_OK and by_rays.exact == by_pixels.exact
    for name in ("point", "cost", "bound", "gap"):
        assert same_bits(getattr(by_rays, name), getattr(by_pixels, name)), name
    assert by_rays.solver.iterations == by_pixels.solver.iterations > 0


def test_bearing_length_and_dtype_do_not_matter():
    inst = ft.makeSyntheticInstance(numCameras=4, imageNoise=0.0, seed=3)
    centers, bearings = world_rays(inst.cameras, inst.imagePoints)
    ref = ft.triangulateRays(centers, bearings, method=ft.METHOD_LOCAL)
    np.testing.assert_allclose(ref.point, inst.point, rtol=0, atol=1e-6 * np.linalg.norm(inst.point))
    scaled = ft.triangulateRays(centers, bearings * np.array([[2.0], [0.5], [7.0], [1e-3]]), method=ft.METHOD_LOCAL)
    np.testing.assert_allclose(scaled.point, ref.point, rtol=1e-12, atol=1e-9)
    column = ft.triangulateRays(centers[:, None, :], bearings[:, None, :].tolist(), method=ft.METHOD_LOCAL)
    assert same_bits(column.point, ref.point)
    single = ft.triangulateRays(centers.astype(np.float32), bearings.astype(np.float32))
    assert single.status == ft.STATUS_OK


def test_parallel_rays_are_a_degenerate_status_not_an_error():
    centers = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    bearings = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]])
    res = ft.triangulateRays(centers, bearings)
    assert res.status == ft.STATUS_DEGENERATE


BAD = {
    "one ray": (np.zeros((1, 3)), [[0.0, 0.0, 1.0]], "at least two rays"),
    "count mismatch": (np.zeros((3, 3)), [[0.0, 0.0, 1.0]] * 2, "one bearing per centre"),
    "centers shape": (np.zeros((2, 2)), [[0.0, 0.0, 1.0]] * 2, "centers"),
    "bearings shape": (np.zeros((2, 3)), np.ones((2, 4)), "bearings"),
    "bearings 3-D": (np.zeros((2, 3)), np.ones((2, 3, 1)), "bearings"),
    "NaN centre": ([[0.0, 0.0, 0.0], [np.nan, 0.0, 0.0]], [[0.0, 0.0, 1.0]] * 2, r"centers\[1\] is not finite"),
    "inf bearing": (np.eye(2, 3), [[0.0, 0.0, 1.0], [0.0, np.inf, 1.0]], r"bearings\[1\] is not finite"),
    "zero bearing": (np.eye(2, 3), [[0.0, 0.0, 1.0], [0.0, 0.0, 0.0]], r"bearings\[1\] has no direction"),
    "string centers": ("abc", [[0.0, 0.0, 1.0]] * 2, "centers"),
    "None bearings": (np.eye(2, 3), None, "bearings"),
    "complex bearings": (np.eye(2, 3), np.ones((2, 3), complex), "bearings"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_misuse_raises_error_naming_the_argument(case):
    centers, bearings, message = BAD[case]
    with pytest.raises(ft.error, match=message) as info:
        ft.triangulateRays(centers, bearings)
    assert info.value.err.startswith("triangulateRays:")


def test_unknown_keyword_and_missing_argument():
    with pytest.raises(ft.error, match="unknown keyword argument 'methd'"):
        ft.triangulateRays(np.eye(2, 3), np.ones((2, 3)), methd=1)
    with pytest.raises(TypeError):
        ft.triangulateRays(np.eye(2, 3))


def test_gil_is_released_during_the_solve():
    # One METHOD_SDP solve on 8 rays that meet nowhere (every view sees about the same pixel, as in
    # SdpMethod.AStallingStageEndsThePointAndABudgetBoundsAllStages): its relaxations stall until the
    # per-point work budget ends them, so the solve is always long enough to
    # observe. A spinning Python thread must keep running meanwhile.
    n = 8
    inst = ft.makeSyntheticInstance(numCameras=n, imageNoise=0.0, calibrationError=1.0, xi=0.5, maxRayAngleDeg=90,
                                    seed=1515, index=1)
    pixels = np.asarray(inst.imagePoints)[0] + np.outer(1e-3 * np.arange(n), [1.0, 0.0])
    centers, bearings = world_rays(inst.cameras, pixels)
    # As few solves in a row as last MIN_SECONDS (one solve is about 0.2 s of CPU since the SDP step
    # runs in a canonical frame, so usually one; spin_during_long_call adds solves, and fails rather
    # than passes when even 8 are too short to observe). The fewer the solves, the stronger the
    # check: a solve that held the GIL would stop the other thread for most of the call.
    def solves(count):
        return lambda: [ft.triangulateRays(centers, bearings, method=ft.METHOD_SDP) for _ in range(count)]

    stall, during, elapsed, count = spin_during_long_call(solves, 1, 8)
    print(f"GIL: the other thread ran {during} times during {count} solve(s) of {elapsed:.3f} s, "
          f"stopped {stall:.3f} s at most")
    assert elapsed >= MIN_SECONDS, f"the solve took {elapsed:.3f} s: too short to observe"
    assert stall < 0.5 * elapsed, f"the other thread could not run for {stall:.3f} s of a {elapsed:.3f} s solve"
