# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""ft.triangulate's per-call conversions: a list or tuple of cameras, a C-contiguous float64 array
of pixels and params= alone take the bindings' direct paths; every other accepted form (any
iterable, a list subclass, other dtypes and layouts, keywords with or without params=) gives the
same result bit for bit, and the refusals name the argument as before."""

import numpy as np
import pytest

import fisheyetri as ft


@pytest.fixture(scope="module")
def instance():
    return ft.makeSyntheticInstance(numCameras=4, imageNoise=1.0, seed=28, index=3)


def same(a, b):
    for name in ("status", "method", "cost", "residual", "exact", "certifiedBy", "iterations"):
        assert getattr(a, name) == getattr(b, name), name
    for name in ("point", "angularErrors", "reprojectionErrors", "viewStatus", "inliers"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)


class CameraList(list):
    pass


def test_every_sequence_of_cameras_gives_the_list_result_bit_for_bit(instance):
    cams, px = list(instance.cameras), np.asarray(instance.imagePoints, dtype=np.float64)
    ref = ft.triangulate(cams, px)
    assert ref.status == ft.STATUS_OK
    for form in (tuple(cams), iter(cams), (c for c in cams), CameraList(cams), np.array(cams, dtype=object)):
        same(ft.triangulate(form, px), ref)


def test_every_accepted_pixel_array_gives_the_float64_result_bit_for_bit(instance):
    cams = list(instance.cameras)
    px = np.asarray(instance.imagePoints, dtype=np.float64)
    ref = ft.triangulate(cams, px)
    fortran = np.asfortranarray(px)
    assert not fortran.flags.c_contiguous
    strided = np.zeros((px.shape[0], 4))
    strided[:, ::2] = px
    for form in (fortran, strided[:, ::2], px.reshape(-1, 1, 2), px.tolist(), px.astype(">f8"), px.view(np.ndarray).copy()):
        same(ft.triangulate(cams, form), ref)
    same(ft.triangulate(cams, np.round(px).astype(np.int64)), ft.triangulate(cams, np.round(px)))


def test_params_alone_keywords_alone_and_both_agree(instance):
    cams, px = list(instance.cameras), np.asarray(instance.imagePoints)
    p = ft.TriangulationParams(method=ft.METHOD_ALGEBRAIC, maxAngularError=0.03)
    same(ft.triangulate(cams, px, params=p), ft.triangulate(cams, px, method=ft.METHOD_ALGEBRAIC, maxAngularError=0.03))
    # keywords override params= whatever their order in the call
    same(ft.triangulate(cams, px, method=ft.METHOD_LOCAL, params=p), ft.triangulate(cams, px, params=p, method=ft.METHOD_LOCAL))
    assert ft.triangulate(cams, px, method=ft.METHOD_LOCAL, params=p).method == ft.METHOD_LOCAL
    same(ft.triangulate(cams, px, params=None), ft.triangulate(cams, px))


def test_refusals_of_the_direct_paths_name_the_argument(instance):
    cams, px = list(instance.cameras), np.asarray(instance.imagePoints)
    with pytest.raises(ft.error, match=r"cameras\[2\] is not a fisheyetri.Camera \(got str\)"):
        ft.triangulate(cams[:2] + ["cam"] + cams[3:], px)
    with pytest.raises(ft.error, match=r"cameras\[1\] is not a fisheyetri.Camera \(got int\)"):
        ft.triangulate(tuple([cams[0], 7] + cams[2:]), px)
    with pytest.raises(ft.error, match=r"cameras\[0\] is not a fisheyetri.Camera \(got NoneType\)"):
        ft.triangulate(iter([None] + cams[1:]), px)
    for bad in ("cams", None, cams[0], 3):
        with pytest.raises(ft.error, match="cameras must be a sequence of fisheyetri.Camera"):
            ft.triangulate(bad, px)
    with pytest.raises(ft.error, match="params must be a fisheyetri.TriangulationParams or None, got dict"):
        ft.triangulate(cams, px, params={"method": ft.METHOD_LOCAL})
    with pytest.raises(ft.error, match="unknown keyword argument 'mehtod'"):
        ft.triangulate(cams, px, params=None, mehtod=1)
    with pytest.raises(ft.error, match=r"imagePoints must have shape \(N, 2\) or \(N, 1, 2\), got shape \(4, 3\)"):
        ft.triangulate(cams, np.zeros((4, 3)))
    with pytest.raises(ft.error, match="imagePoints must have a real numeric dtype"):
        ft.triangulate(cams, px.astype(complex))
