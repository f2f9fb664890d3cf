# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Issue 27 in Python: covariance, distanceInterval, direction, STATUS_AT_INFINITY, the settings."""

import numpy as np
import pytest

import fisheyetri as ft


def _rays(seed=3, n=4):
    rng = np.random.default_rng(seed)
    X = np.array([0.3, -0.2, 8.0])
    c = rng.normal(size=(n, 3))
    w = X - c
    w /= np.linalg.norm(w, axis=1)[:, None]
    w += 2e-3 * rng.normal(size=w.shape)
    return c, w


def test_covariance_is_a_symmetric_positive_definite_3x3_that_scales_with_the_noise():
    c, w = _rays()
    assert np.all(np.isnan(ft.triangulateRays(c, w).covariance))  # by default: not computed
    asked = ft.UNCERTAINTY_COVARIANCE | ft.UNCERTAINTY_FAR_INTERVAL
    r = ft.triangulateRays(c, w, uncertainty=asked)
    assert r.status == ft.STATUS_OK
    C = r.covariance
    assert C.shape == (3, 3) and C.dtype == np.float64
    np.testing.assert_allclose(C, C.T, rtol=0, atol=1e-15 * np.abs(C).max())
    assert np.all(np.linalg.eigvalsh(C) > 0)
    r3 = ft.triangulateRays(c, w, angularSigma=3e-3, uncertainty=asked)
    np.testing.assert_allclose(r3.covariance, 9 * C, rtol=1e-12)
    assert np.linalg.norm(r.direction) == pytest.approx(1.0)


def test_points_at_infinity_have_a_status_a_direction_and_an_open_interval():
    r = ft.triangulateRays(np.array([[0, 0, 0], [1, 0, 0.0]]), np.array([[-0.01, 0, 1], [0.01, 0, 1.0]]))
    assert r.status == ft.STATUS_AT_INFINITY
    assert ft.statusToString(r.status) == "AT_INFINITY"
    assert np.all(np.isnan(r.covariance))
    assert r.direction[2] == pytest.approx(1.0)
    lo, hi = r.distanceInterval
    assert 0 < lo < np.inf and hi == np.inf


def test_interval_on_request_holds_the_estimate_and_widens_with_the_confidence():
    c, w = _rays()
    r95 = ft.triangulateRays(c, w, uncertainty=ft.UNCERTAINTY_ALL)
    r99 = ft.triangulateRays(c, w, uncertainty=ft.UNCERTAINTY_ALL, confidence=0.99)
    d = np.linalg.norm(r95.point - c.mean(axis=0))
    assert r95.distanceInterval[0] < d < r95.distanceInterval[1]
    assert r99.distanceInterval[0] < r95.distanceInterval[0] and r99.distanceInterval[1] > r95.distanceInterval[1]
    # By default a near point gets no interval (only far points do).
    assert np.all(np.isnan(ft.triangulateRays(c, w).distanceInterval))


@pytest.mark.parametrize("field,value", [("pixelSigma", 0.0), ("angularSigma", -1.0), ("confidence", 0.2), ("uncertainty", 9)])
def test_uncertainty_settings_out_of_range_raise_naming_the_field(field, value):
    c, w = _rays()
    with pytest.raises(ft.error, match=field):
        ft.triangulateRays(c, w, **{field: value})
