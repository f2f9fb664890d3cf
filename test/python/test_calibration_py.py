# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Python calibration readers: cv::omnidir FileStorage (read, write), Kalibr camchain, basalt JSON.

Fixtures: test/data/ (see its NOTICE.md) and data/omnidir-tutorial (calibrated here with
cv2.omnidir when opencv-contrib-python is installed). Reference values are independent of the
readers: the fixtures' numbers, basalt's projection formulas in numpy, cv2.omnidir.projectPoints.
"""

import json
import math
import os
from pathlib import Path

import numpy as np
import pytest

import fisheyetri as ft

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "test" / "data"
SHIPPED = ROOT / "data"


def fixture(name):
    return DATA / name


def sample_points():
    """Camera-frame points up to 85 degrees off the optical axis, several depths."""
    pts = []
    for theta in (0.0, 0.2, 0.6, 1.0, 1.3, math.radians(85)):
        for phi in (0.0, 1.0, 2.5, 4.0, 5.5):
            for r in (0.3, 2.0, 15.0):
                pts.append([r * math.sin(theta) * math.cos(phi), r * math.sin(theta) * math.sin(phi), r * math.cos(theta)])
    return np.array(pts)


def in_camera_frame(cam, X):
    """World points of a camera whose pose is applied: X_world = R^T (X_cam - t)."""
    return (cam.R.T @ (X - cam.t).T).T


def basalt_eucm(fx, fy, cx, cy, alpha, beta, X):
    d = np.sqrt(beta * (X[:, 0] ** 2 + X[:, 1] ** 2) + X[:, 2] ** 2)
    den = alpha * d + (1 - alpha) * X[:, 2]
    return np.column_stack([fx * X[:, 0] / den + cx, fy * X[:, 1] / den + cy])


def basalt_ds(fx, fy, cx, cy, xi, alpha, X):
    d1 = np.linalg.norm(X, axis=1)
    k = xi * d1 + X[:, 2]
    d2 = np.sqrt(X[:, 0] ** 2 + X[:, 1] ** 2 + k**2)
    den = alpha * d2 + (1 - alpha) * k
    return np.column_stack([fx * X[:, 0] / den + cx, fy * X[:, 1] / den + cy])


def rodrigues(r):
    r = np.asarray(r, dtype=float)
    a = np.linalg.norm(r)
    if a == 0:
        return np.eye(3)
    k = r / a
    Kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(a) * Kx + (1 - math.cos(a)) * Kx @ Kx


def raises_mentioning(fn, *needles):
    with pytest.raises(ft.error) as info:
        fn()
    text = str(info.value)
    for n in needles:
        assert str(n) in text, f"{n!r} not in {text!r}"
    assert info.value.err  # the C++ message alone
    return info.value


# ----------------------------------------------------------------------------- cv::omnidir


def three_cameras():
    K = np.array([[408.9, -0.63, 630.3], [0, 410.5, 431.9], [0, 0, 1.0]])
    D = [-0.0083, 0.0118, 0.0228, -0.0042]
    return [
        ft.Camera(K=K, D=D, xi=1.0534, R=[0.1 * i, -0.2, 0.3 + 0.05 * i], t=[0.5, -0.4 * i, 1.5 + i], imageSize=(1280, 960))
        for i in range(3)
    ]


@pytest.mark.parametrize("ext", [".xml", ".yml", ".yaml", ".json"])
def test_omnidir_write_read_round_trip(tmp_path, ext):
    cams = three_cameras()
    path = tmp_path / ("calib" + ext)
    ft.writeOmnidirCalibration(path, cams)  # os.PathLike
    back = ft.readOmnidirCalibration(str(path))  # str
    assert isinstance(back, list) and len(back) == 3
    for a, b in zip(cams, back):
        assert isinstance(b, ft.Camera)
        np.testing.assert_allclose(b.K, a.K, atol=1e-12)
        np.testing.assert_allclose(b.D, a.D, atol=1e-15)
        assert b.xi == pytest.approx(a.xi, abs=1e-15)
        assert b.imageSize == (1280, 960)
        np.testing.assert_allclose(b.R, a.R, atol=1e-14)
        np.testing.assert_allclose(b.t, a.t, atol=1e-14)


def test_omnidir_fixture_with_rvecs_tvecs_and_xi_as_matrix():
    cams = ft.readOmnidirCalibration(fixture("omnidir_calib_rvecs_tvecs.yml"))
    assert len(cams) == 2
    assert cams[0].xi == 1.0534
    assert cams[0].K[0, 1] == -0.63
    assert cams[0].imageSize == (1280, 960)
    np.testing.assert_allclose(cams[0].rvec, [0.1, -0.2, 0.3], atol=1e-14)
    np.testing.assert_array_equal(cams[1].t, [0, 0, 2])
    np.testing.assert_array_equal(cams[1].R, np.eye(3))
    np.testing.assert_allclose(cams[0].R, rodrigues([0.1, -0.2, 0.3]), atol=1e-14)


def test_omnidir_file_without_extrinsics_gives_one_identity_camera(tmp_path):
    path = tmp_path / "intrinsics.yml"
    path.write_text(
        "%YAML:1.0\n---\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
        "   data: [ 400., 0., 320., 0., 400., 240., 0., 0., 1. ]\n"
        "distortion_coefficients: [ 0., 0., 0., 0. ]\nxi: 0.9\n"
    )
    cams = ft.readOmnidirCalibration(path)
    assert len(cams) == 1
    assert cams[0].xi == 0.9
    np.testing.assert_array_equal(cams[0].R, np.eye(3))


def test_omnidir_errors_are_fisheyetri_error_naming_file_and_key(tmp_path):
    raises_mentioning(lambda: ft.readOmnidirCalibration("/nonexistent/dir/calib.yml"), "/nonexistent/dir/calib.yml",
                      "cannot open")
    path = tmp_path / "noxi.yml"
    path.write_text(
        "%YAML:1.0\n---\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
        "   data: [ 400., 0., 320., 0., 400., 240., 0., 0., 1. ]\ndistortion_coefficients: [ 0., 0., 0., 0. ]\n"
    )
    raises_mentioning(lambda: ft.readOmnidirCalibration(path), str(path), "missing key 'xi'")


def test_omnidir_writer_refuses_bad_camera_lists(tmp_path):
    a = ft.Camera(K=[[400, 0, 320], [0, 400, 240], [0, 0, 1]], xi=0.9)
    b = ft.Camera(K=[[401, 0, 320], [0, 400, 240], [0, 0, 1]], xi=0.9)
    path = tmp_path / "bad.yml"
    raises_mentioning(lambda: ft.writeOmnidirCalibration(path, [a, b]), "camera 1", "share")
    raises_mentioning(lambda: ft.writeOmnidirCalibration(path, []), "no cameras")
    raises_mentioning(lambda: ft.writeOmnidirCalibration(path, [a, "not a camera"]), "cameras[1]")
    raises_mentioning(lambda: ft.writeOmnidirCalibration(tmp_path / "missing" / "c.yml", [a]))
    assert not path.exists()


def test_path_arguments_must_be_paths():
    raises_mentioning(lambda: ft.readOmnidirCalibration(3), "path must be a str or os.PathLike")
    raises_mentioning(lambda: ft.readKalibrCamera(fixture("kalibr_chain3.yaml"), 0), "key must be a str")


def test_read_cameras_are_usable_and_picklable(tmp_path):
    import pickle

    cams = ft.readOmnidirCalibration(fixture("omnidir_calib_rvecs_tvecs.yml"))
    assert pickle.loads(pickle.dumps(cams)) == cams
    X = np.array([[0.1, 0.2, 3.0]])
    uv = ft.projectPoints(X, cams[1])
    assert np.all(np.isfinite(uv))


# ----------------------------------------------------------------------------- Kalibr


def test_kalibr_chain_composes_T_cn_cnm1_so_that_camera_0_is_the_world():
    cams = ft.readKalibrCamchain(fixture("kalibr_chain3.yaml"))
    assert len(cams) == 3
    assert cams[0].xi == 0.8
    np.testing.assert_array_equal(cams[0].K, [[820.5, 0, 376.0], [0, 818.25, 240.5], [0, 0, 1]])
    assert cams[0].D[3] == -0.0004
    assert cams[0].imageSize == (752, 480)
    assert cams[1].xi == 1.1
    assert cams[2].xi == 0.0
    np.testing.assert_array_equal(cams[2].D, [0, 0, 0, 0])
    np.testing.assert_array_equal(cams[0].R, np.eye(3))
    # A point of camera 0's frame moved by hand through the fixture's T_c1_c0 and T_c2_c1.
    X = np.array([0.3, -0.2, 2.0])
    X1 = np.array([-0.232379101415377, -0.198, 2.0226687087129394])
    X2 = np.array([-0.2792534173554586, -0.44862842029959193, 2.019484490786346])
    np.testing.assert_allclose(cams[0].R @ X + cams[0].t, X, atol=1e-15)
    np.testing.assert_allclose(cams[1].R @ X + cams[1].t, X1, atol=1e-14)
    np.testing.assert_allclose(cams[2].R @ X + cams[2].t, X2, atol=1e-14)


def test_kalibr_chain_by_hand_from_the_yaml_matrices():
    """The same composition from the YAML's T_cn_cnm1 parsed here (numbers copied from the file)."""
    T1 = np.array([[0.9781476007338057, 0.0, -0.20791169081775934, -0.11], [0.0, 1.0, 0.0, 0.002],
                   [0.20791169081775934, 0.0, 0.9781476007338057, 0.004], [0, 0, 0, 1.0]])
    T2 = np.array([[0.9997133135246662, 0.0014334323766688492, 0.023900544620445656, -0.095],
                   [0.0014334323766688492, 0.9928328381166558, -0.11950272310222829, -0.01],
                   [-0.023900544620445656, 0.11950272310222829, 0.992546151641322, 0.03], [0, 0, 0, 1.0]])
    cams = ft.readKalibrCamchain(str(fixture("kalibr_chain3.yaml")))
    for cam, T in ((cams[1], T1), (cams[2], T2 @ T1)):
        np.testing.assert_allclose(cam.R, T[:3, :3], atol=1e-12)
        np.testing.assert_allclose(cam.t, T[:3, 3], atol=1e-12)


def test_kalibr_pinhole_equidistant_reads_and_unknown_models_raise(tmp_path):
    cam = ft.readKalibrCamchain(fixture("kalibr_pinhole_equidistant.yaml"))[0]
    assert cam.model == "OPENCV_FISHEYE"
    np.testing.assert_array_equal(cam.params, [461.487, 460.629, 356.557, 289.161, -0.0117, 0.0212, -0.0221, 0.0088])
    path = tmp_path / "scaramuzza.yaml"
    path.write_text("cam0:\n  camera_model: scaramuzza\n  intrinsics: [0.6, 1.1, 460.0, 459.0, 365.0, 249.0]\n"
                    "  distortion_model: none\n  resolution: [752, 480]\n")
    raises_mentioning(lambda: ft.readKalibrCamchain(path), str(path), "camera_model 'scaramuzza'", "'omni'")


def test_kalibr_missing_file_and_keys():
    raises_mentioning(lambda: ft.readKalibrCamchain("/nonexistent/camchain.yaml"), "/nonexistent/camchain.yaml",
                      "cannot open")
    path = fixture("kalibr_wiki_example_omni_radtan.yaml")
    raises_mentioning(lambda: ft.readKalibrCamchain(path), "missing key 'cam0'")
    raises_mentioning(lambda: ft.readKalibrCamera(path, "cam7"), "missing key 'cam7'")


def test_kalibr_single_camera_entries_of_the_wiki_example():
    path = fixture("kalibr_wiki_example_omni_radtan.yaml")
    c1 = ft.readKalibrCamera(path, "cam1")
    assert isinstance(c1, ft.Camera)
    assert c1.xi == 0.80065662
    assert (c1.K[0, 0], c1.K[1, 1], c1.K[0, 2], c1.K[1, 2]) == (833.006, 830.345, 373.850, 253.749)
    assert c1.D[0] == -0.33518750 and c1.D[3] == 0.00057686
    assert c1.imageSize == (752, 480)
    np.testing.assert_array_equal(c1.R, np.eye(3))
    c0 = ft.readKalibrCamera(str(path), "cam0_chain_example")
    assert c0.xi == 0.671111239995445


# ----------------------------------------------------------------------------- basalt


def test_basalt_ucm_projects_as_basalt():
    cams = ft.readBasaltCalibration(fixture("basalt_ucm.json"))
    assert len(cams) == 2
    params = [(190.978, 190.973, 254.932, 256.897, 0.629), (300.0, 299.0, 376.0, 240.0, 0.4)]
    Xc = sample_points()
    for cam, (fx, fy, cx, cy, alpha) in zip(cams, params):
        assert cam.model == "UCM"
        np.testing.assert_array_equal(cam.params, [fx, fy, cx, cy, alpha])
        uv = ft.projectPoints(in_camera_frame(cam, Xc), cam)
        np.testing.assert_allclose(uv, basalt_eucm(fx, fy, cx, cy, alpha, 1.0, Xc), atol=1e-8)
    assert cams[0].imageSize == (512, 512)
    assert cams[1].imageSize == (752, 480)


def test_basalt_pose_is_T_imu_cam_inverted():
    cams = ft.readBasaltCalibration(fixture("basalt_ucm.json"))
    # Pose 0: p = (-0.0168, -0.0689, 0.0051), q = 90 degrees about (0.1, -0.2, 1).
    axis = np.array([0.1, -0.2, 1.0])
    R_imu_cam = rodrigues(axis / np.linalg.norm(axis) * math.pi / 2)
    p = np.array([-0.0168, -0.0689, 0.0051])
    np.testing.assert_allclose(cams[0].R, R_imu_cam.T, atol=1e-12)
    np.testing.assert_allclose(cams[0].center, p, atol=1e-12)


def test_basalt_eucm_and_ds_read_as_their_models():
    Xc = sample_points()
    for name, beta in (("basalt_eucm_beta1.json", 1.0), ("basalt_eucm_beta_not1.json", 1.127)):
        cam = ft.readBasaltCalibration(fixture(name))[0]
        assert cam.model == "EUCM"
        np.testing.assert_allclose(ft.projectPoints(in_camera_frame(cam, Xc), cam),
                                   basalt_eucm(460.76, 459.40, 365.89, 249.33, 0.59, beta, Xc), atol=1e-8)
    ds = ft.readBasaltCalibration(fixture("basalt_ds_alpha0.json"))
    assert len(ds) == 2 and ds[0].model == "DOUBLE_SPHERE" and ds[0].params[4] == 0.85
    np.testing.assert_allclose(ft.projectPoints(in_camera_frame(ds[0], Xc), ds[0]),
                               basalt_ds(349.75, 348.72, 365.89, 249.33, 0.85, 0.0, Xc), atol=1e-8)


def test_basalt_ds_and_kb4_read_and_unknown_types_raise(tmp_path):
    assert [c.model for c in ft.readBasaltCalibration(fixture("euroc_ds_calib.json"))] == ["DOUBLE_SPHERE"] * 2
    assert ft.readBasaltCalibration(fixture("basalt_kb4.json"))[0].model == "OPENCV_FISHEYE"
    path = tmp_path / "bal.json"
    path.write_text(Path(fixture("basalt_ucm.json")).read_text().replace('"ucm"', '"bal"'))
    raises_mentioning(lambda: ft.readBasaltCalibration(path), "value0.intrinsics[0].camera_type", "'bal'")
    raises_mentioning(lambda: ft.readBasaltCalibration("/nonexistent/calib.json"), "cannot open")


# ----------------------------------------------------------------------------- real presets

# Real calibrations shipped under test/data (basalt's data/, BSD-3-Clause: NOTICE.md, LICENSE.basalt).
BASALT_PRESETS = {"euroc_ds_calib.json": "DOUBLE_SPHERE", "tumvi_512_ds_calib.json": "DOUBLE_SPHERE",
                  "euroc_eucm_calib.json": "EUCM", "tumvi_512_eucm_calib.json": "EUCM",
                  "t265_kb4_calib.json": "OPENCV_FISHEYE"}


def basalt_kb4(fx, fy, cx, cy, k1, k2, k3, k4, X):
    """basalt's KannalaBrandtCamera4: d(theta) = theta (1 + k1 theta^2 + ... + k4 theta^8) along the
    image direction of (x, y)."""
    r = np.hypot(X[:, 0], X[:, 1])
    theta = np.arctan2(r, X[:, 2])
    t2 = theta * theta
    d = theta * (1 + t2 * (k1 + t2 * (k2 + t2 * (k3 + t2 * k4))))
    scale = np.where(r > 1e-12, d / np.where(r > 1e-12, r, 1.0), 1.0 / X[:, 2])
    return np.column_stack([fx * X[:, 0] * scale + cx, fy * X[:, 1] * scale + cy])


def basalt_project(kind, p, X):
    if kind == "ds":
        return basalt_ds(p["fx"], p["fy"], p["cx"], p["cy"], p["xi"], p["alpha"], X)
    if kind == "eucm":
        return basalt_eucm(p["fx"], p["fy"], p["cx"], p["cy"], p["alpha"], p["beta"], X)
    assert kind == "kb4", kind
    return basalt_kb4(p["fx"], p["fy"], p["cx"], p["cy"], p["k1"], p["k2"], p["k3"], p["k4"], X)


def pixel_grid(size, steps=13):
    """Pixels over the whole image, corners and edges included (half a pixel inside)."""
    u = np.linspace(0.5, size[0] - 0.5, steps)
    v = np.linspace(0.5, size[1] - 0.5, steps)
    return np.array([[a, b] for a in u for b in v])


@pytest.mark.parametrize("name", sorted(BASALT_PRESETS))
def test_every_real_basalt_preset_projects_and_lifts_by_basalts_formula_over_the_image(name):
    """Each camera of a real basalt calibration: its parameters as the file has them, its centre the
    file's T_imu_cam translation, and its projection of points up to 85 degrees off axis, and the
    lift of pixels over the whole image, as basalt's own model formula (in numpy above) has them."""
    doc = json.loads(fixture(name).read_text())["value0"]
    cams = ft.readBasaltCalibration(fixture(name))
    assert len(cams) == len(doc["intrinsics"]) == 2
    Xc = sample_points()
    for k, (cam, entry) in enumerate(zip(cams, doc["intrinsics"])):
        kind, p = entry["camera_type"], entry["intrinsics"]
        assert cam.model == BASALT_PRESETS[name], (name, k)
        assert cam.imageSize == tuple(doc["resolution"][k]), (name, k)
        names = ft.modelParamNames(cam.model)
        np.testing.assert_array_equal(cam.params, [p[n] for n in names], err_msg=f"{name} camera {k}")
        T = doc["T_imu_cam"][k]
        np.testing.assert_allclose(cam.center, [T["px"], T["py"], T["pz"]], atol=1e-12, err_msg=f"{name} camera {k}")
        # Forward: every sample point whose pixel (basalt's formula) lies in the image.
        expected = basalt_project(kind, p, Xc)
        inside = np.all((expected >= 0) & (expected <= np.array(cam.imageSize)), axis=1)
        assert inside.sum() >= 40, (name, k, int(inside.sum()))
        uv, status = ft.projectPoints(in_camera_frame(cam, Xc[inside]), cam, return_status=True)
        assert np.all(status == ft.LIFT_OK), (name, k)
        np.testing.assert_allclose(uv, expected[inside], atol=1e-8, err_msg=f"{name} camera {k}")
        # Inverse: pixels over the whole image lift to rays that basalt's formula images there.
        grid = pixel_grid(cam.imageSize)
        rays, status = ft.liftPoints(grid, cam, return_status=True)
        ok = status == ft.LIFT_OK
        assert ok.mean() >= 0.75, (name, k, float(ok.mean()))  # the corners of the widest lenses may not lift
        np.testing.assert_allclose(basalt_project(kind, p, rays[ok]), grid[ok], atol=1e-6, err_msg=f"{name} camera {k}")


def kalibr_omni_radtan(xi, fu, fv, pu, pv, k1, k2, r1, r2, X):
    """Kalibr's 'omni' (Mei) model with 'radtan' distortion: the unit-sphere point projected from
    (0, 0, -xi), then radial (k1, k2) and tangential (r1, r2) distortion, then fu, fv, pu, pv."""
    Xs = X / np.linalg.norm(X, axis=1, keepdims=True)
    mx, my = Xs[:, 0] / (Xs[:, 2] + xi), Xs[:, 1] / (Xs[:, 2] + xi)
    r2_ = mx * mx + my * my
    radial = 1 + k1 * r2_ + k2 * r2_ * r2_
    dx = mx * radial + 2 * r1 * mx * my + r2 * (r2_ + 2 * mx * mx)
    dy = my * radial + r1 * (r2_ + 2 * my * my) + 2 * r2 * mx * my
    return np.column_stack([fu * dx + pu, fv * dy + pv])


@pytest.mark.parametrize("entry", ["cam1", "cam0_chain_example"])
def test_the_real_kalibr_omni_radtan_preset_projects_and_lifts_by_kalibrs_formula(entry):
    """The Kalibr wiki's omni/radtan entries: projection of points up to 85 degrees off axis and the
    lift of pixels over the whole image, as Kalibr's model formula (in numpy above) has them."""
    values = {  # the file's intrinsics [xi, fu, fv, pu, pv] and distortion_coeffs [k1, k2, r1, r2]
        "cam1": ([0.80065662, 833.006, 830.345, 373.850, 253.749], [-0.33518750, 0.13211436, 0.00055967, 0.00057686]),
        "cam0_chain_example": ([0.671111239995445, 770.7765589675081, 770.5559465743702, 362.1635863019238,
                                247.88842203540298],
                               [-0.3524047797899213, 0.16207450943423096, 0.00036919741711283124, 0.000988523976270618]),
    }
    (xi, fu, fv, pu, pv), (k1, k2, r1, r2) = values[entry]
    cam = ft.readKalibrCamera(fixture("kalibr_wiki_example_omni_radtan.yaml"), entry)
    assert cam.model == "UNIFIED" and cam.imageSize == (752, 480)
    Xc = sample_points()
    expected = kalibr_omni_radtan(xi, fu, fv, pu, pv, k1, k2, r1, r2, Xc)
    # Where the radtan polynomial still grows with the angle (it folds past ~60 degrees here) and
    # the pixel is in the image.
    inside = np.all((expected >= 0) & (expected <= np.array(cam.imageSize)), axis=1) & (Xc[:, 2] > 0.6 * np.linalg.norm(Xc, axis=1))
    assert inside.sum() >= 20, int(inside.sum())
    uv, status = ft.projectPoints(in_camera_frame(cam, Xc[inside]), cam, return_status=True)
    assert np.all(status == ft.LIFT_OK)
    np.testing.assert_allclose(uv, expected[inside], atol=1e-8)
    grid = pixel_grid(cam.imageSize)
    rays, status = ft.liftPoints(grid, cam, return_status=True)
    ok = status == ft.LIFT_OK
    assert ok.mean() >= 0.75, float(ok.mean())
    np.testing.assert_allclose(kalibr_omni_radtan(xi, fu, fv, pu, pv, k1, k2, r1, r2, rays[ok]), grid[ok], atol=1e-6)


# ----------------------------------------------------------------------------- OpenCV interop


@pytest.mark.reference("cv2")
def test_a_cv2_filestorage_in_opencvs_sample_layout_reads_back(tmp_path):
    cv2 = pytest.importorskip("cv2")
    K = np.array([[408.9, 0.0, 630.3], [0, 410.5, 431.9], [0, 0, 1.0]])
    D = np.array([[-0.0083, 0.0118, 0.0228, -0.0042]])
    ext = np.array([[0.1, -0.2, 0.3, 0.5, -0.4, 1.5], [0.0, 0.05, 0.0, 0.0, 0.0, 2.0]])
    path = str(tmp_path / "cv2_calib.yml")
    fs = cv2.FileStorage(path, cv2.FILE_STORAGE_WRITE)
    fs.write("image_width", 1280)
    fs.write("image_height", 960)
    fs.write("camera_matrix", K)
    fs.write("distortion_coefficients", D)
    fs.write("xi", 1.0534)
    fs.write("extrinsic_parameters", ext)
    fs.release()
    cams = ft.readOmnidirCalibration(path)
    assert len(cams) == 2
    np.testing.assert_allclose(cams[0].rvec, ext[0, :3], atol=1e-14)
    np.testing.assert_allclose(cams[1].t, ext[1, 3:], atol=1e-14)
    # ... and a file written by fisheyetri reads in cv2.
    out = str(tmp_path / "ft_calib.yml")
    ft.writeOmnidirCalibration(out, cams)
    fs = cv2.FileStorage(out, cv2.FILE_STORAGE_READ)
    np.testing.assert_allclose(fs.getNode("camera_matrix").mat(), K, atol=1e-12)
    assert fs.getNode("xi").real() == pytest.approx(1.0534, abs=1e-15)
    fs.release()


def omnidir_tutorial_calibration():
    """cv2.omnidir.calibrate on the shipped chessboard detections: (cams, objectPoints, imagePoints, idx)."""
    cv2 = pytest.importorskip("cv2")
    if not hasattr(cv2, "omnidir"):
        pytest.skip("cv2 without the contrib omnidir module")
    fs = cv2.FileStorage(str(SHIPPED / "omnidir-tutorial" / "omni_calib_data.xml"), cv2.FILE_STORAGE_READ)
    n = fs.getNode("objectPoints")
    obj = [n.at(i).mat().reshape(-1, 1, 3).astype(np.float64) for i in range(n.size())]
    n = fs.getNode("imagePoints")
    img = [n.at(i).mat().reshape(-1, 1, 2).astype(np.float64) for i in range(n.size())]
    node = fs.getNode("imageSize")  # a sequence "1280 960"
    size = (int(node.at(0).real()), int(node.at(1).real()))
    fs.release()
    criteria = (cv2.TERM_CRITERIA_COUNT + cv2.TERM_CRITERIA_EPS, 200, 1e-8)
    rms, K, xi, D, rvecs, tvecs, idx = cv2.omnidir.calibrate(obj, img, size, None, None, None, 0, criteria)
    idx = np.asarray(idx).ravel()
    cams = [ft.Camera(K=K, D=D.ravel(), xi=float(np.ravel(xi)[0]), R=np.ravel(r), t=np.ravel(t), imageSize=size)
            for r, t in zip(rvecs, tvecs)]
    return cams, obj, img, idx, (K, D, xi)


@pytest.mark.reference("cv2")
def test_shipped_chessboard_calibration_written_and_read_back_projects_like_cv2(tmp_path):
    cv2 = pytest.importorskip("cv2")
    cams, obj, img, idx, (K, D, xi) = omnidir_tutorial_calibration()
    assert len(cams) >= 2
    path = tmp_path / "omni_calib.yml"
    ft.writeOmnidirCalibration(path, cams)
    back = ft.readOmnidirCalibration(path)
    assert len(back) == len(cams)
    for k, cam in enumerate(back):
        X = obj[idx[k]].reshape(-1, 3)
        ours = ft.projectPoints(X, cam)
        theirs, _ = cv2.omnidir.projectPoints(X.reshape(-1, 1, 3), cams[k].rvec, cams[k].t, K, float(np.ravel(xi)[0]), D)
        np.testing.assert_allclose(ours, theirs.reshape(-1, 2), atol=1e-6)
        # and the calibration reprojects the detections to about a pixel
        assert np.mean(np.linalg.norm(ours - img[idx[k]].reshape(-1, 2), axis=1)) < 2.0


@pytest.mark.parametrize("ext", [".xml", ".yml", ".json"])
def test_opencv_calibrations_written_by_cv2_filestorage_read_as_their_model(tmp_path, ext):
    """Files written by OpenCV's own FileStorage, in the layout of its calibration sample: the reader's
    model and projections are those of cv2.projectPoints / cv2.fisheye.projectPoints."""
    cv2 = pytest.importorskip("cv2")
    K = np.array([[657.47, 0.0, 319.5], [0.0, 655.1, 239.5], [0.0, 0.0, 1.0]])
    rng = np.random.default_rng(3)
    th, ph = rng.uniform(0, 0.45, 40), rng.uniform(0, 2 * math.pi, 40)
    X = np.column_stack([np.sin(th) * np.cos(ph), np.sin(th) * np.sin(ph), np.cos(th)]) * 2.0
    cases = {
        "5": ([-0.418, 0.507, 0.0012, -0.0009, -0.578], 0, "FULL_OPENCV"),
        "8": ([0.12, -0.34, 0.0011, -0.0007, 0.09, 0.21, -0.15, 0.3], 0, "FULL_OPENCV"),
        "14 (zero prism, tilt)": ([0.12, -0.34, 0.0011, -0.0007, 0.09, 0.21, -0.15, 0.3] + [0.0] * 6, 0, "FULL_OPENCV"),
        "fisheye 4": ([-0.0055, 0.0412, -0.0387, 0.0067], 1, "OPENCV_FISHEYE"),
    }
    for name, (d, fisheye, model) in cases.items():
        path = str(tmp_path / f"calib_{len(d)}_{fisheye}{ext}")
        fs = cv2.FileStorage(path, cv2.FILE_STORAGE_WRITE)
        fs.write("image_width", 640)
        fs.write("image_height", 480)
        fs.write("fisheye_model", fisheye)
        fs.write("camera_matrix", K)
        fs.write("distortion_coefficients", np.array(d).reshape(-1, 1))
        fs.release()
        assert ft.detectCalibrationFormat(path) == "opencv", name
        cam = ft.readCameras(path)[0]
        assert cam.model == model and tuple(cam.imageSize) == (640, 480), name
        ours = np.asarray(ft.projectPoints(X, cam)).reshape(-1, 2)
        if fisheye:
            theirs = cv2.fisheye.projectPoints(X.reshape(-1, 1, 3), np.zeros(3), np.zeros(3), K, np.array(d))[0]
        else:
            theirs = cv2.projectPoints(X, np.zeros(3), np.zeros(3), K, np.array(d))[0]
        np.testing.assert_allclose(ours, theirs.reshape(-1, 2), atol=1e-9, err_msg=name)
