# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Every lens model from Python: Camera(model=..., params=...), cam.model, cam.params, pickling
of every model (and of the version-1 tuple state), the new readers, and COLMAP's pixel
convention against pycolmap itself."""

import copyreg
import math
import pickle
from pathlib import Path

import numpy as np
import pytest

import fisheyetri as ft

DATA = Path(__file__).resolve().parents[2] / "test" / "data"
PRESETS = Path(__file__).resolve().parents[3] / "shared" / "data" / "calibration-presets"

# One camera of every model (params in the model's order, as the README's table).
MODELS = {
    "UNIFIED": [310.0, 305.0, 640.0, 480.0, 1.3, -0.05, 0.01, 0.001, -0.002],
    "UCM": [460.5, 459.25, 370.75, 250.25, 0.629],
    "EUCM": [460.76, 459.41, 365.89, 249.33, 0.59, 1.127],
    "DOUBLE_SPHERE": [158.29, 158.27, 254.96, 256.89, -0.172, 0.593],
    "OPENCV_FISHEYE": [286.6, 286.46, 422.28, 395.22, -0.0068, 0.045, -0.0435, 0.0084],
    "FOV": [460.5, 459.25, 370.75, 250.25, 0.925],
    "PINHOLE": [460.5, 459.25, 370.75, 250.25],
    "SIMPLE_PINHOLE": [460.5, 370.75, 250.25],
    "SIMPLE_RADIAL": [460.5, 370.75, 250.25, -0.12],
    "RADIAL": [460.5, 370.75, 250.25, -0.12, 0.02],
    "OPENCV": [460.5, 459.25, 370.75, 250.25, -0.28, 0.07, 0.0002, -0.0003],
    "FULL_OPENCV": [460.5, 459.25, 370.75, 250.25, -0.28, 0.07, 0.0002, -0.0003, 0.01, 0.05, 0.002, 0.001],
    "EQUIRECTANGULAR": [2048.0, 1024.0],
}


def model_camera(name, **kw):
    return ft.Camera(model=name, params=MODELS[name.upper()], R=[0.1, -0.2, 0.3], t=[1.0, 2.0, -0.5], **kw)


@pytest.mark.parametrize("name", sorted(MODELS))
def test_camera_of_every_model_by_name_or_constant_has_its_model_and_params(name):
    by_name = model_camera(name.lower(), imageSize=(2048, 1024))
    by_constant = ft.Camera(model=getattr(ft, "MODEL_" + name), params=np.array(MODELS[name]),
                            R=[0.1, -0.2, 0.3], t=[1.0, 2.0, -0.5], imageSize=(2048, 1024))
    assert by_name == by_constant
    assert by_name.model == name
    assert isinstance(by_name.params, np.ndarray) and by_name.params.dtype == np.float64
    np.testing.assert_array_equal(by_name.params, MODELS[name])
    assert ft.modelParamNames(name) and len(ft.modelParamNames(name)) == len(MODELS[name])
    assert ft.modelToString(getattr(ft, "MODEL_" + name)) == name and ft.modelFromString(name.lower()) == getattr(ft, "MODEL_" + name)
    assert 0 < by_name.maxRayAngle() <= math.pi
    assert repr(by_name).startswith("fisheyetri.Camera(")
    # A ray well inside the model's range projects and lifts back to itself.
    angle = min(0.5, 0.5 * by_name.maxRayAngle())
    ray = np.array([[math.sin(angle) * 0.6, math.sin(angle) * 0.8, math.cos(angle)]])
    X = (by_name.R.T @ (3.0 * ray.T - by_name.t[:, None])).T
    uv, st = ft.projectPoints(X, by_name, return_status=True)
    assert st[0] == ft.LIFT_OK
    b = ft.liftPoints(uv, by_name)
    np.testing.assert_allclose(b[0], ray[0], atol=1e-9)


def test_classic_unified_constructor_is_unchanged_and_matches_the_model_form():
    K = np.array([[310.0, 0.0, 640.0], [0.0, 305.0, 480.0], [0.0, 0.0, 1.0]])
    classic = ft.Camera(K=K, D=[-0.05, 0.01, 0.001, -0.002], xi=1.3, R=[0.1, -0.2, 0.3], t=[1.0, 2.0, -0.5])
    assert classic.model == "UNIFIED"
    np.testing.assert_array_equal(classic.params, MODELS["UNIFIED"])
    assert classic == model_camera("UNIFIED")


def test_model_camera_misuse_raises_error_naming_the_argument():
    with pytest.raises(ft.error, match="unknown camera model 'stereo'; known models: .*DOUBLE_SPHERE"):
        ft.Camera(model="stereo", params=[1, 2, 3])
    with pytest.raises(ft.error, match="DOUBLE_SPHERE camera takes 6 parameters"):
        ft.Camera(model="DOUBLE_SPHERE", params=[1, 2, 3])
    with pytest.raises(ft.error, match="DOUBLE_SPHERE parameter xi = 1.5"):
        ft.Camera(model="DOUBLE_SPHERE", params=[300, 300, 376, 240, 1.5, 0.5])
    with pytest.raises(ft.error, match="either K, D, xi .* or model and params"):
        ft.Camera(K=np.eye(3), model="PINHOLE", params=[1, 1, 0, 0])
    with pytest.raises(ft.error, match="params is required with model"):
        ft.Camera(model="PINHOLE")
    with pytest.raises(ft.error, match="params needs model"):
        ft.Camera(params=[1, 1, 0, 0])
    with pytest.raises(ft.error, match="model 42 is not a MODEL_"):
        ft.Camera(model=42, params=[1, 1, 0, 0])
    with pytest.raises(ft.error, match="model must be a model name"):
        ft.Camera(model=1.5, params=[1, 1, 0, 0])
    with pytest.raises(ft.error, match="params must be a vector"):
        ft.Camera(model="PINHOLE", params=np.ones((2, 2)))


@pytest.mark.parametrize("name", sorted(MODELS))
def test_every_model_pickles_bit_for_bit(name):
    cam = model_camera(name, imageSize=(2048, 1024))
    for proto in range(2, pickle.HIGHEST_PROTOCOL + 1):
        back = pickle.loads(pickle.dumps(cam, protocol=proto))
        assert back == cam and back.model == name
        np.testing.assert_array_equal(back.R, cam.R)
        np.testing.assert_array_equal(back.params, cam.params)


class _OldPickle:
    """Pickles as fisheyetri <= issue 11 did: Camera with the version-1 state (K, D, xi, R, t, size)."""

    def __init__(self, state):
        self.state = state

    def __reduce__(self):
        return (copyreg.__newobj__, (ft.Camera,), self.state)


def test_version_1_tuple_pickles_still_load_bit_for_bit(fisheye):
    K = tuple(fisheye.K.ravel())
    state = (K, tuple(fisheye.D), fisheye.xi, tuple(fisheye.R.ravel()), tuple(fisheye.t), (1280, 960))
    # Protocol 1 pickles the reduce call as it is (protocol 2+ would insist on the stand-in's class).
    back = pickle.loads(pickle.dumps(_OldPickle(state), protocol=1))
    assert isinstance(back, ft.Camera) and back.model == "UNIFIED"
    np.testing.assert_array_equal(back.K, fisheye.K)  # the skew too
    np.testing.assert_array_equal(back.R, fisheye.R)
    assert back.imageSize == (1280, 960) and back.xi == fisheye.xi
    with pytest.raises(ft.error, match="state version 9 is not supported"):
        pickle.loads(pickle.dumps(_OldPickle({"version": 9, "fields": {}}), protocol=1))


def test_version_2_pickles_with_their_skew_field_still_load_bit_for_bit(fisheye):
    """Version 2 kept a UNIFIED camera's skew in a field of its own; version 3 puts it after the
    nine parameters, one layout for every model."""
    assert fisheye.K[0, 1] != 0.0
    state = {"version": 2, "fields": {"model": "UNIFIED", "params": list(fisheye.params), "skew": float(fisheye.K[0, 1]),
                                      "R": list(fisheye.R.ravel()), "t": list(fisheye.t), "imageSize": fisheye.imageSize}}
    back = pickle.loads(pickle.dumps(_OldPickle(state), protocol=1))
    assert back == fisheye
    np.testing.assert_array_equal(back.K, fisheye.K)
    np.testing.assert_array_equal(back.R, fisheye.R)
    new = fisheye.__getstate__()
    assert new["version"] == 3 and sorted(new["fields"]) == ["R", "imageSize", "model", "params", "t"]
    assert new["fields"]["params"] == list(fisheye.params) + [fisheye.K[0, 1]]
    pinhole = ft.Camera(model="PINHOLE", params=[500, 510, 320, 240])
    assert pinhole.__getstate__()["fields"]["params"] == [500, 510, 320, 240]


# ----------------------------------------------------------------------------- readers


def test_colmap_cameras_read_as_a_dict_by_camera_id_with_centres_moved_half_a_pixel():
    cams = ft.readColmapCameras(DATA / "colmap_cameras.txt")
    assert sorted(cams) == [1, 2, 5]
    assert [c.model for c in cams.values()] == ["OPENCV_FISHEYE", "PINHOLE", "EUCM"]
    np.testing.assert_allclose(cams[2].params, [458.654, 457.296, 367.215, 248.375], rtol=0, atol=1e-12)
    assert cams[1].imageSize == (848, 800)
    assert ft.detectCalibrationFormat(DATA / "colmap_cameras.txt") == "colmap"
    assert [c.model for c in ft.readCameras(DATA / "colmap_cameras.txt")] == ["OPENCV_FISHEYE", "PINHOLE", "EUCM"]
    np.testing.assert_array_equal(ft.colmapToOpenCVPixels([[10.5, 3.0], [0.5, 0.5]]), [[10.0, 2.5], [0.0, 0.0]])


def test_camodocal_mei_reads_as_unified():
    cam = ft.readCamodocalCamera(DATA / "camodocal_mei.yaml")
    assert cam.model == "UNIFIED" and cam.xi == 0.75 and cam.imageSize == (752, 480)
    np.testing.assert_array_equal(cam.params, [820.5, 818.25, 376.0, 240.5, 0.75, -0.3, 0.15, -0.0005, 0.0007])
    assert ft.detectCalibrationFormat(DATA / "camodocal_mei.yaml") == "camodocal"


def test_every_shipped_preset_reads_through_the_dispatcher():
    expected = {
        "euroc_ds_calib.json": "DOUBLE_SPHERE", "tumvi_512_ds_calib.json": "DOUBLE_SPHERE",
        "euroc_eucm_calib.json": "EUCM", "tumvi_512_eucm_calib.json": "EUCM", "t265_kb4_calib.json": "OPENCV_FISHEYE",
    }
    for name, model in expected.items():
        cams = ft.readCameras(DATA / name)
        assert len(cams) == 2 and all(c.model == model for c in cams), name
    assert ft.readKalibrCamera(DATA / "kalibr_wiki_example_omni_radtan.yaml", "cam1").model == "UNIFIED"


# The VINS-Fusion MEI files are GPL-3.0: not shipped, read from ../shared/data when it is there.
@pytest.mark.skipif(not PRESETS.is_dir(), reason="no ../shared/data/calibration-presets beside the repository")
def test_vins_fusion_presets_read_through_the_dispatcher():
    for name in ("vins_fusion_euroc_cam0_mei.yaml", "vins_fusion_euroc_cam1_mei.yaml"):
        cams = ft.readCameras(PRESETS / name)
        assert len(cams) == 1 and cams[0].model == "UNIFIED", name


def test_writer_refuses_a_non_unified_camera(tmp_path):
    with pytest.raises(ft.error, match="camera 0 is a DOUBLE_SPHERE camera"):
        ft.writeOmnidirCalibration(tmp_path / "x.yml", [model_camera("DOUBLE_SPHERE")])


# ----------------------------------------------------------------------------- COLMAP itself

COLMAP_MODELS = {  # COLMAP's parameter lists, in COLMAP's convention (centres at half-integers)
    "SIMPLE_PINHOLE": [460.5, 1000.25, 1000.75],
    "PINHOLE": [460.5, 459.25, 1000.25, 1000.75],
    "SIMPLE_RADIAL": [460.5, 1000.25, 1000.75, -0.12],
    "RADIAL": [460.5, 1000.25, 1000.75, -0.12, 0.02],
    "OPENCV": [460.5, 459.25, 1000.25, 1000.75, -0.28, 0.07, 0.0002, -0.0003],
    "OPENCV_FISHEYE": [460.5, 459.25, 1000.25, 1000.75, -0.0117, 0.0212, -0.0221, 0.0088],
    "FULL_OPENCV": [460.5, 459.25, 1000.25, 1000.75, -0.28, 0.07, 0.0002, -0.0003, 0.01, 0.05, 0.002, 0.001],
    "FOV": [460.5, 459.25, 1000.25, 1000.75, 0.925],
    "SIMPLE_RADIAL_FISHEYE": [460.5, 1000.25, 1000.75, -0.02],
    "RADIAL_FISHEYE": [460.5, 1000.25, 1000.75, -0.02, 0.003],
    "SIMPLE_FISHEYE": [460.5, 1000.25, 1000.75],
    "FISHEYE": [460.5, 459.25, 1000.25, 1000.75],
    "EUCM": [460.5, 459.25, 1000.25, 1000.75, 0.59, 1.127],
    "EQUIRECTANGULAR": [2048.0, 1024.0],
}


def _colmap_rays(name):
    wide = name == "EQUIRECTANGULAR"
    angles = np.radians([0.0, 10.0, 25.0, 38.0] + ([60.0, 80.0] if "FISHEYE" in name or name in ("FOV", "EUCM") else [])
                        + ([100.0, 150.0, 175.0] if wide else []))
    rays = [[math.sin(a) * math.cos(p), math.sin(a) * math.sin(p), math.cos(a)] for a in angles for p in (0.4, 2.1, 3.7, 5.3)]
    return np.array(rays)


@pytest.mark.reference("pycolmap")
@pytest.mark.parametrize("name", sorted(COLMAP_MODELS))
def test_colmap_cameras_txt_written_by_pycolmap_projects_like_pycolmap_after_the_shift(tmp_path, name):
    pycolmap = pytest.importorskip("pycolmap")
    if not hasattr(pycolmap.CameraModelId, name):
        pytest.skip(f"this pycolmap has no {name}")
    size = (2048, 1024) if name == "EQUIRECTANGULAR" else (2000, 2000)  # every sampled ray inside the image
    cam = pycolmap.Camera(model=name, width=size[0], height=size[1], params=COLMAP_MODELS[name], camera_id=3)
    rec = pycolmap.Reconstruction()
    rec.add_camera(cam)
    rec.write_text(str(tmp_path))  # COLMAP's own cameras.txt
    ours = ft.readColmapCameras(tmp_path / "cameras.txt")[3]
    assert ours.imageSize == size
    rays = _colmap_rays(name)
    theirs = np.asarray(cam.img_from_cam(rays))  # COLMAP's pixels, centres at half-integers
    uv = ft.projectPoints(2.0 * rays, ours)
    np.testing.assert_allclose(uv, ft.colmapToOpenCVPixels(theirs), rtol=0, atol=1e-9)
    # And COLMAP's observations, shifted, lift to the rays.
    b = ft.liftPoints(ft.colmapToOpenCVPixels(theirs), ours)
    np.testing.assert_allclose(b, rays, rtol=0, atol=1e-9)
