# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""fisheyetri.perturbCalibration: the synthetic protocol's calibration error on a rig, seeded."""

import math

import numpy as np
import pytest

import fisheyetri as ft


def rig():
    K = np.array([[410.0, 0.6, 630.0], [0.0, 405.0, 430.0], [0.0, 0.0, 1.0]])
    return [ft.Camera(K=K, D=[-0.01, 0.012, 0.002, -0.004], xi=1.05, R=[0.3, -0.2, 0.1], t=[5.0, -2.0, 7.0],
                      imageSize=(1280, 960)),
            ft.Camera(K=K, xi=0.5, R=[-0.4, 0.9, 2.0], t=[-30.0, 12.0, 40.0])]


def test_perturb_calibration_is_seeded_and_stays_within_the_error():
    cams = rig()
    a = ft.perturbCalibration(cams, 0.5, seed=7, index=3)
    assert a == ft.perturbCalibration(cams, 0.5, seed=7, index=3)
    assert a != ft.perturbCalibration(cams, 0.5, seed=7, index=4)
    for c, p in zip(cams, a):
        for i, j in ((0, 0), (1, 1), (0, 2), (1, 2)):
            assert abs(p.K[i, j] / c.K[i, j] - 1.0) <= 0.005 + 1e-12
        assert p.K[0, 1] == c.K[0, 1]  # the skew only with perturbSkew
        assert abs(p.xi / c.xi - 1.0) <= 0.005 + 1e-12
        np.testing.assert_array_less(np.abs(p.center / c.center - 1.0), 0.005 + 1e-9)
        np.testing.assert_array_equal(p.D, c.D)
        assert p.imageSize == c.imageSize
        assert np.abs(p.R - c.R).max() > 1e-6


def test_perturb_calibration_zero_error_keeps_the_rig():
    cams = rig()
    for rot in (ft.ROTATION_ENTRIES_REORTHONORMALIZED, ft.ROTATION_ANGLES):
        for c, p in zip(cams, ft.perturbCalibration(cams, 0.0, rotationPerturbation=rot, perturbSkew=True)):
            np.testing.assert_array_equal(p.K, c.K)
            np.testing.assert_allclose(p.R, c.R, atol=1e-14)
            np.testing.assert_allclose(p.t, c.t, atol=1e-12)


@pytest.mark.parametrize("call, word", [
    (lambda: ft.perturbCalibration(rig(), -1.0), "calibrationError"),
    (lambda: ft.perturbCalibration(rig(), 100.0), "calibrationError"),
    (lambda: ft.perturbCalibration(rig(), math.nan), "calibrationError"),
    (lambda: ft.perturbCalibration(rig(), 1.0, rotationPerturbation=9), "rotationPerturbation"),
    (lambda: ft.perturbCalibration([], 1.0), "empty"),
    (lambda: ft.perturbCalibration([rig()[0], "camera"], 1.0), "cameras[1]"),
    (lambda: ft.perturbCalibration(rig(), 1.0, seed=-1), "seed"),
])
def test_perturb_calibration_bad_arguments_raise_naming_them(call, word):
    with pytest.raises(ft.error, match=word.replace("[", r"\[").replace("]", r"\]")):
        call()
