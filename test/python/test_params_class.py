# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""ft.TriangulationParams: fields, types, repr, equality, pickle, check(), and params= in every entry point."""

import copy
import pickle

import numpy as np
import pytest

import fisheyetri as ft

# The C++ defaults (result.hpp), restated independently of the bindings.
DEFAULTS = {
    "method": ft.METHOD_AUTO,
    "minDistanceRel": 1e-6,
    "maxDistanceRel": 1e6,
    "degenerateTol": 1e-12,
    "localXtolRel": 1e-13,
    "localMaxIterations": 500,
    "sdpSparse": False,
    "certRelTol": 1e-5,
    "certAbsTol": 1e-14,
    "sdpMaxIterations": 100,
    "sdpTolerance": 1e-8,
    "maxAngularError": 0.0,
    "minTriangulationAngle": 0.0,
    "consensusMaxProofViews": 16,
    "inlierRule": ft.INLIERS_AT_POINT_MSAC,
}
# A valid value other than the default for every field.
OTHER = {
    "method": ft.METHOD_SDP,
    "minDistanceRel": 1e-4,
    "maxDistanceRel": 1e4,
    "degenerateTol": 1e-10,
    "localXtolRel": 1e-9,
    "localMaxIterations": 50,
    "sdpSparse": True,
    "certRelTol": 1e-4,
    "certAbsTol": 1e-12,
    "sdpMaxIterations": 60,
    "sdpTolerance": 1e-6,
    "maxAngularError": 0.03,
    "minTriangulationAngle": 0.02,
    "consensusMaxProofViews": 8,
    "inlierRule": ft.INLIERS_AT_POINT,
    "pixelSigma": 0.5,
    "angularSigma": 2e-3,
    "confidence": 0.9,
    "uncertainty": ft.UNCERTAINTY_ALL,
    "exportCertificates": True,
}
# A value of the right type outside the valid range, per field (ranges in TriangulationParams::check).
OUT_OF_RANGE = {
    "method": 7,
    "minDistanceRel": 0.5,
    "maxDistanceRel": 1.0,
    "degenerateTol": 1.5,
    "localXtolRel": 0.5,
    "localMaxIterations": 0,
    "certRelTol": -1.0,
    "certAbsTol": 2.0,
    "sdpMaxIterations": 0,
    "sdpTolerance": 1e-2,  # was std::invalid_argument from the SDP solver
    "maxAngularError": 1.6,  # >= pi/2: the view cones are no longer convex
    "minTriangulationAngle": -0.1,
    "consensusMaxProofViews": 65,
    "inlierRule": 3,
}
WRONG_TYPE = [
    ("method", 1.5),
    ("method", "METHOD_AUTO"),
    ("minDistanceRel", "small"),
    ("minDistanceRel", None),
    ("localMaxIterations", 2.0),
    ("sdpSparse", "yes"),
    ("sdpTolerance", [1e-8]),
]


@pytest.fixture(scope="module")
def instance():
    return ft.makeSyntheticInstance(numCameras=3, imageNoise=1.0, seed=11, index=2)


def world_rays(inst):
    bearings = np.array([c.R.T @ ft.liftPoints(p[None], c)[0] for c, p in zip(inst.cameras, inst.imagePoints)])
    return np.array([c.center for c in inst.cameras]), bearings


def test_defaults_match_the_cpp_struct():
    p = ft.TriangulationParams()
    assert {name: getattr(p, name) for name in DEFAULTS} == DEFAULTS
    assert p.method == ft.METHOD_AUTO


def test_every_field_round_trips_through_the_constructor_and_attributes():
    built = ft.TriangulationParams(**OTHER)
    assert {name: getattr(built, name) for name in OTHER} == OTHER
    assigned = ft.TriangulationParams()
    for name, value in OTHER.items():
        setattr(assigned, name, value)
        assert getattr(assigned, name) == value and type(getattr(assigned, name)) is type(value), name
    assert assigned == built


def test_repr_names_the_method_and_evaluates_back():
    p = ft.TriangulationParams(method=ft.METHOD_LOCAL, localMaxIterations=7, sdpTolerance=1e-6)
    text = repr(p)
    assert text.startswith("fisheyetri.TriangulationParams(method=METHOD_LOCAL, ")
    assert "localMaxIterations=7" in text and "sdpTolerance=1e-06" in text
    assert "method=METHOD_AUTO" in repr(ft.TriangulationParams())
    names = {n: getattr(ft, n) for n in dir(ft) if n.startswith("METHOD_")}
    assert eval(text.replace("fisheyetri.", "ft."), {"ft": ft, **names}) == p
    assert "method=9" in repr(ft.TriangulationParams(method=9))  # not a method: shown as the number


@pytest.mark.parametrize("field, value", WRONG_TYPE)
def test_wrong_types_raise_error_naming_the_field(field, value):
    with pytest.raises(ft.error, match=field):
        ft.TriangulationParams(**{field: value})
    p = ft.TriangulationParams()
    with pytest.raises(ft.error, match=field):
        setattr(p, field, value)
    assert p == ft.TriangulationParams()  # a rejected value leaves the field as it was


def test_unknown_fields_and_positional_arguments_are_rejected():
    with pytest.raises(ft.error, match="mehtod"):
        ft.TriangulationParams(mehtod=1)
    with pytest.raises(ft.error, match="keyword arguments only"):
        ft.TriangulationParams(1)
    with pytest.raises(AttributeError):
        ft.TriangulationParams().mehtod = 1


@pytest.mark.parametrize("field", sorted(OUT_OF_RANGE))
def test_check_raises_error_naming_the_field_out_of_range(field):
    p = ft.TriangulationParams(**{field: OUT_OF_RANGE[field]})  # types only: the value is kept
    with pytest.raises(ft.error, match=field if field != "method" else "method 7"):
        p.check()
    ft.TriangulationParams(**{field: OTHER.get(field, DEFAULTS[field])}).check()


@pytest.mark.parametrize("field", sorted(OUT_OF_RANGE))
def test_every_entry_point_rejects_each_out_of_range_setting(field, instance):
    centers, bearings = world_rays(instance)
    tracks = instance.imagePoints[None]
    bad = {field: OUT_OF_RANGE[field]}
    name = field if field != "method" else "method 7"
    calls = {
        "triangulate": lambda **kw: ft.triangulate(instance.cameras, instance.imagePoints, **kw),
        "triangulateRays": lambda **kw: ft.triangulateRays(centers, bearings, **kw),
        "triangulatePoints": lambda **kw: ft.triangulatePoints(instance.cameras, tracks, **kw),
    }
    for where, call in calls.items():
        for kwargs in (bad, {"params": ft.TriangulationParams(**bad)}):
            with pytest.raises(ft.error) as info:
                call(**kwargs)
            assert info.value.err.startswith(where + ":") and name in info.value.err, info.value.err


def test_loose_sdp_tolerance_in_range_still_certifies(instance):
    res = ft.triangulate(instance.cameras, instance.imagePoints, method=ft.METHOD_SDP, sdpTolerance=1e-4)
    assert res.status == ft.STATUS_OK and np.isfinite(res.bound)
    assert res.residualLowerBound <= res.residual + 1e-15


def results_equal(a, b):
    for name in ("status", "method", "cost", "residual", "exact", "certifiedBy", "iterations"):
        assert getattr(a, name) == getattr(b, name), name
    for name in ("point", "angularErrors", "reprojectionErrors", "viewStatus"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)


def test_params_equal_the_keyword_form_in_every_entry_point(instance):
    settings = {"method": ft.METHOD_LOCAL, "localMaxIterations": 40, "localXtolRel": 1e-10}
    p = ft.TriangulationParams(**settings)
    results_equal(ft.triangulate(instance.cameras, instance.imagePoints, params=p),
                  ft.triangulate(instance.cameras, instance.imagePoints, **settings))
    centers, bearings = world_rays(instance)
    results_equal(ft.triangulateRays(centers, bearings, params=p), ft.triangulateRays(centers, bearings, **settings))
    tracks = np.stack([instance.imagePoints, instance.imagePoints + 0.5])
    by_params = ft.triangulatePoints(instance.cameras, tracks, params=p)
    by_keywords = ft.triangulatePoints(instance.cameras, tracks, **settings)
    for a, b in zip(by_params, by_keywords):
        results_equal(a, b)
    assert ft.triangulate(instance.cameras, instance.imagePoints, params=p).method == ft.METHOD_LOCAL


def test_keywords_override_the_fields_of_params(instance):
    p = ft.TriangulationParams(method=ft.METHOD_ALGEBRAIC)
    res = ft.triangulate(instance.cameras, instance.imagePoints, params=p, method=ft.METHOD_LOCAL)
    assert res.method == ft.METHOD_LOCAL and res.iterations > 0
    assert p.method == ft.METHOD_ALGEBRAIC  # params itself is not changed
    results_equal(ft.triangulate(instance.cameras, instance.imagePoints, params=None),
                  ft.triangulate(instance.cameras, instance.imagePoints))


def test_params_of_another_type_raise_error_naming_params(instance):
    with pytest.raises(ft.error, match="params must be a fisheyetri.TriangulationParams"):
        ft.triangulate(instance.cameras, instance.imagePoints, params={"method": ft.METHOD_LOCAL})
    with pytest.raises(ft.error, match="unknown keyword argument 'mehtod'"):
        ft.triangulate(instance.cameras, instance.imagePoints, mehtod=1)


def test_equality_is_field_by_field_and_instances_are_unhashable():
    assert ft.TriangulationParams() == ft.TriangulationParams()
    assert ft.TriangulationParams(sdpSparse=True) != ft.TriangulationParams()
    assert ft.TriangulationParams() != DEFAULTS
    with pytest.raises(TypeError):
        hash(ft.TriangulationParams())


def test_pickle_state_is_versioned_by_field_name():
    p = ft.TriangulationParams(**OTHER)
    state = p.__getstate__()
    assert state == {"version": 2, "fields": OTHER}
    for proto in range(2, pickle.HIGHEST_PROTOCOL + 1):
        assert pickle.loads(pickle.dumps(p, protocol=proto)) == p
    assert copy.deepcopy(p) == p and copy.copy(p) == p
    partial = ft.TriangulationParams.__new__(ft.TriangulationParams)
    partial.__setstate__({"version": 2, "fields": {"method": ft.METHOD_LOCAL}})  # missing fields: defaults
    assert partial == ft.TriangulationParams(method=ft.METHOD_LOCAL)


@pytest.mark.parametrize("state, message", [
    ({"version": 3, "fields": {}}, "version 3"),
    ({"version": 2, "fields": {"mehtod": 1}}, "mehtod"),
    ({"version": 2, "fields": {"method": "AUTO"}}, "method"),
    ({"fields": {}}, "version"),
])
def test_bad_pickle_states_raise_error(state, message):
    p = ft.TriangulationParams.__new__(ft.TriangulationParams)
    with pytest.raises(ft.error, match=message):
        p.__setstate__(state)


def test_docs_come_from_the_field_table_and_show_the_auto_default():
    for fn in (ft.triangulate, ft.triangulateRays, ft.triangulatePoints):
        assert "method: int = METHOD_AUTO" in fn.__doc__.split("\n\n")[0], fn.__name__
    for fn in (ft.triangulate, ft.triangulateRays, ft.triangulatePoints, ft.TriangulationParams):
        doc = fn.__doc__
        assert "method (int, default METHOD_AUTO)" in doc, fn.__name__
        assert "METHOD_ALGEBRAIC" not in doc.split("method (int, default")[1].split(")")[0]
        for method in ("METHOD_AUTO", "METHOD_SDP", "METHOD_LOCAL", "METHOD_ALGEBRAIC"):
            assert method in doc, (fn.__name__, method)
        for field in DEFAULTS:
            assert f"  {field} (" in doc, (fn.__name__, field)
    for field in DEFAULTS:
        assert getattr(ft.TriangulationParams, field).__doc__.startswith(f"{field} -> ")
