# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""The ``fisheyetri`` command line (fisheyetri.cli): round trips on synthetic rigs written in the
calibration formats, the outputs parsed back independently, and every bad-input path (non-zero
exit, a one-line message, no output file and no temporary left behind)."""

import csv
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import fisheyetri as ft
from fisheyetri import cli
from fisheyetri import io as ftio

K = np.array([[320.0, 0.0, 640.0], [0.0, 318.0, 480.0], [0.0, 0.0, 1.0]])
D = [-0.02, 0.004, 0.0005, -0.0003]
XI = 0.9
SIZE = (1280, 960)


def look_at(center, target=(0.0, 0.0, 0.0), up=(0.0, 0.0, 1.0)):
    """R (world -> camera) of a camera at center whose optical axis points at target."""
    z = np.asarray(target, float) - np.asarray(center, float)
    z /= np.linalg.norm(z)
    x = np.cross(z, up)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return np.vstack([x, y, z])


def ring_rig(n=4, radius=3.0):
    cams = []
    for k in range(n):
        a = 2 * math.pi * k / n
        C = np.array([radius * math.cos(a), radius * math.sin(a), 0.3 * (k % 2)])
        R = look_at(C)
        cams.append(ft.Camera(K=K, D=D, xi=XI, R=R, t=-(R @ C), imageSize=SIZE))
    return cams


def synthetic_tracks(cams, P=60, seed=7, noise=0.0, drop=True):
    """Points in a ball of radius 1 about the origin, projected into every camera; with drop, each
    point loses a random subset of views (keeping at least two)."""
    rng = np.random.default_rng(seed)
    X = rng.uniform(-1, 1, size=(P, 3))
    tracks = np.stack([ft.projectPoints(X, c) for c in cams], axis=1)  # (P, V, 2)
    tracks = tracks + rng.uniform(-noise, noise, size=tracks.shape)
    if drop:
        V = len(cams)
        for p in range(P):
            keep = rng.choice(V, size=rng.integers(2, V + 1), replace=False)
            mask = np.ones(V, bool)
            mask[keep] = False
            tracks[p, mask] = np.nan
    return X, tracks


def write_obs(path, tracks, ids=None):
    with open(path, "w", newline="") as f:
        ftio.write_observations(f, tracks, ids)
    return path


def run(argv, capsys):
    rc = cli.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return rc, out, err


def parse_ply(path):
    """An independent ASCII PLY reader: header properties and the vertex rows."""
    lines = Path(path).read_text().splitlines()
    assert lines[0] == "ply" and lines[1] == "format ascii 1.0"
    end = lines.index("end_header")
    header = lines[:end]
    count = int(next(l for l in header if l.startswith("element vertex")).split()[2])
    props = [l.split()[2] for l in header if l.startswith("property")]
    rows = [l.split() for l in lines[end + 1 :]]
    assert len(rows) == count
    return props, {name: np.array([float(r[k]) for r in rows]) for k, name in enumerate(props)}


def no_temporaries(folder):
    return [p.name for p in Path(folder).iterdir() if p.name.endswith(".tmp")]


@pytest.fixture
def rig_files(tmp_path):
    cams = ring_rig()
    rig = tmp_path / "rig.yml"
    ft.writeOmnidirCalibration(rig, cams)
    X, tracks = synthetic_tracks(cams)
    obs = write_obs(tmp_path / "obs.csv", tracks)
    return cams, rig, obs, X, tracks


# ----------------------------------------------------------------------------- round trips


@pytest.mark.parametrize("method", ["local", "algebraic", "sdp", "auto"])
def test_round_trip_ply_and_csv_recover_the_points(rig_files, tmp_path, capsys, method):
    cams, rig, obs, X, tracks = rig_files
    out = tmp_path / "points.ply"
    table = tmp_path / "points.csv"
    rc, stdout, err = run(["triangulate", "--cameras", rig, "--observations", obs, "--out", out, "--csv", table,
                           "--method", method, "--threads", "1", "--no-progress"], capsys)
    assert rc == 0, err
    assert "OK" in stdout and "exact" in stdout and "points/s" in stdout  # the summary table
    props, ply = parse_ply(out)
    for name in ("x", "y", "z", "status", "cost", "bound", "exact"):
        assert name in props
    assert len(ply["x"]) == len(X)
    idx = ply["point_index"].astype(int)
    est = np.column_stack([ply["x"], ply["y"], ply["z"]])
    np.testing.assert_allclose(est, X[idx], atol=1e-6)
    assert np.all(ply["status"] == ft.STATUS_OK)
    assert np.all(ply["cost"] > 1 - 1e-9)
    with open(table, newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(X)
    assert tuple(rows[0].keys()) == ftio.POINT_CSV_COLUMNS
    for k, r in enumerate(rows):
        assert r["point_id"] == str(k)
        np.testing.assert_allclose([float(r["x"]), float(r["y"]), float(r["z"])], X[k], atol=1e-6)
        assert r["status"] == "OK"
        assert int(r["views"]) == int(np.sum(np.isfinite(tracks[k, :, 0])))
        assert float(r["mean_reprojection_px"]) < 1e-5
        assert float(r["mean_angular_deg"]) < 1e-6
    if method in ("sdp", "auto"):
        # Noise-free tracks: every point is certified, with a finite bound at the optimum (the
        # residual is ~0, so the gap is below certAbsTol = 1e-14 plus round-off).
        assert all(r["method"] == method.upper() for r in rows)
        assert all(r["exact"] == "1" for r in rows)
        assert np.all(ply["exact"] == 1)
        assert all(math.isfinite(float(r["bound"])) for r in rows)
        assert np.all(np.isfinite(ply["bound"]))
        assert all(float(r["bound"]) >= float(r["cost"]) - 1e-12 for r in rows)  # q* >= g
        assert all(abs(float(r["gap"])) <= 1e-12 for r in rows)
    if method in ("local", "algebraic"):
        assert all(r["bound"] == "nan" and r["exact"] == "0" for r in rows)
    assert no_temporaries(tmp_path) == []


def test_auto_certifies_noisy_tracks_with_bounds_below_their_optima(tmp_path, capsys):
    """With 0.5 px of noise the residuals are not ~0: the certificate and its bound mean something.
    Measured: AUTO certifies all 60 points (certificate 1), as on the C++ protocol."""
    cams = ring_rig()
    rig = tmp_path / "rig.yml"
    ft.writeOmnidirCalibration(rig, cams)
    X, tracks = synthetic_tracks(cams, noise=0.5, seed=11)
    obs = write_obs(tmp_path / "obs.csv", tracks)
    table = tmp_path / "points.csv"
    rc, _, err = run(["triangulate", "--cameras", rig, "--observations", obs, "--out", tmp_path / "points.ply",
                      "--csv", table, "--method", "auto", "--threads", "1", "--no-progress", "-q"], capsys)
    assert rc == 0, err
    with open(table, newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(X)
    residuals = np.array([float(r["residual"]) for r in rows])
    assert np.all(residuals > 1e-12)  # the noise is visible in f
    assert all(r["method"] == "AUTO" and r["status"] == "OK" and r["exact"] == "1" for r in rows)
    for r in rows:
        f, lower = float(r["residual"]), float(r["residual_lower_bound"])
        assert math.isfinite(lower) and lower <= f
        assert float(r["gap"]) == pytest.approx(f - lower, abs=1e-15)
        assert float(r["gap"]) <= 1e-9 * f + 1e-15  # AUTO's certificate tolerance
        assert float(r["bound"]) >= float(r["cost"]) - 1e-15


def test_csv_and_colmap_output_formats(rig_files, tmp_path, capsys):
    cams, rig, obs, X, tracks = rig_files
    out = tmp_path / "points3D.txt"
    rc, _, err = run(["triangulate", "--cameras", rig, "--observations", obs, "--out", out, "--method", "local",
                      "--no-progress", "-q"], capsys)  # .txt -> COLMAP
    assert rc == 0, err
    lines = [l for l in out.read_text().splitlines() if not l.startswith("#")]
    assert len(lines) == len(X)
    # POINT2D_IDX: the index of the observation among that camera's observations in file order.
    per_camera = {}
    with open(obs, newline="") as f:
        for r in csv.DictReader(f):
            per_camera.setdefault(int(r["camera_id"]), []).append(int(r["point_id"]))
    for l in lines:
        tok = l.split()
        pid = int(tok[0])  # point ids 0.. are not all positive: 1-based rows
        np.testing.assert_allclose([float(t) for t in tok[1:4]], X[pid - 1], atol=1e-6)
        assert tok[4:7] == ["128", "128", "128"]
        track = list(map(int, tok[8:]))
        assert len(track) == 2 * int(np.sum(np.isfinite(tracks[pid - 1, :, 0])))
        for image_id, p2d in zip(track[::2], track[1::2]):
            assert per_camera[image_id - 1][p2d] == pid - 1
    # Distinct positive integer labels are COLMAP's POINT3D_IDs.
    ids = [str(100 + k) for k in range(len(X))]
    obs_ids = write_obs(tmp_path / "obs_ids.csv", tracks, ids)
    out_ids = tmp_path / "ids.txt"
    rc, _, err = run(["triangulate", "--cameras", rig, "--observations", obs_ids, "--out", out_ids, "--format", "colmap",
                      "--method", "local", "--no-progress", "-q"], capsys)
    assert rc == 0, err
    got = sorted(int(l.split()[0]) for l in out_ids.read_text().splitlines() if not l.startswith("#"))
    assert got == [100 + k for k in range(len(X))]
    out_csv = tmp_path / "only.dat"
    rc, _, err = run(["triangulate", "--cameras", rig, "--observations", obs, "--out", out_csv, "--format", "csv",
                      "--method", "algebraic", "--no-progress", "-q"], capsys)
    assert rc == 0, err
    assert out_csv.read_text().splitlines()[0] == ",".join(ftio.POINT_CSV_COLUMNS)


def test_kalibr_rig_with_different_intrinsics_and_string_point_ids(tmp_path, capsys):
    """A Kalibr camchain written here (omni + radtan, T_cn_cnm1 chained) read by the CLI."""
    cams = []
    intr = [(0.8, 300.0, 301.0, 640.0, 480.0), (1.1, 280.0, 279.0, 630.0, 470.0), (0.6, 350.0, 350.0, 650.0, 490.0)]
    lines = []
    R_prev, t_prev = np.eye(3), np.zeros(3)
    centers = [np.array([0.0, 0.0, -3.0]), np.array([2.5, 0.0, -2.0]), np.array([-2.0, 1.5, -2.5])]
    for k, (xi, fu, fv, pu, pv) in enumerate(intr):
        if k == 0:
            R, t = np.eye(3), np.zeros(3)
        else:
            # camera k relative to camera 0 (the world): looks at the scene centre (0, 0, 0) + 3 along z of cam0
            C0 = centers[k] - centers[0]
            R = look_at(C0, target=(0.0, 0.0, 3.0), up=(0.0, -1.0, 0.0))
            t = -(R @ C0)
        cams.append(ft.Camera(K=[[fu, 0, pu], [0, fv, pv], [0, 0, 1]], D=[0.01, -0.002, 0.0001, 0.0002], xi=xi, R=R, t=t,
                              imageSize=(1280, 960)))
        lines.append(f"cam{k}:")
        if k > 0:  # T_cn_cnm1 = T_cn_world * T_world_cnm1
            T = np.eye(4)
            T[:3, :3] = R @ R_prev.T
            T[:3, 3] = t - R @ R_prev.T @ t_prev
            lines.append("  T_cn_cnm1:")
            for row in T:
                lines.append("  - [" + ", ".join(repr(float(v)) for v in row) + "]")
        lines += ["  camera_model: omni", f"  intrinsics: [{xi}, {fu}, {fv}, {pu}, {pv}]", "  distortion_model: radtan",
                  "  distortion_coeffs: [0.01, -0.002, 0.0001, 0.0002]", "  resolution: [1280, 960]"]
        R_prev, t_prev = R, t
    rig = tmp_path / "camchain.yaml"
    rig.write_text("\n".join(lines) + "\n")
    back = ft.readKalibrCamchain(rig)
    for a, b in zip(cams, back):
        np.testing.assert_allclose(b.R, a.R, atol=1e-12)
        np.testing.assert_allclose(b.t, a.t, atol=1e-12)
    rng = np.random.default_rng(3)
    X = rng.uniform(-0.7, 0.7, size=(25, 3)) + [0, 0, 3.0]
    tracks = np.stack([ft.projectPoints(X, c) for c in cams], axis=1)
    assert np.all(np.isfinite(tracks))
    ids = [f"pt-{k:03d}" for k in range(len(X))]
    obs = write_obs(tmp_path / "obs.csv", tracks, ids)
    out = tmp_path / "out.csv"
    rc, stdout, err = run(["triangulate", "--cameras", rig, "--observations", obs, "--out", out, "--method", "local",
                           "--no-progress"], capsys)
    assert rc == 0, err
    assert "kalibr" in stdout
    with open(out, newline="") as f:
        rows = list(csv.DictReader(f))
    assert [r["point_id"] for r in rows] == ids
    np.testing.assert_allclose([[float(r[c]) for c in "xyz"] for r in rows], X, atol=1e-6)


def test_basalt_rig_is_detected(tmp_path, capsys):
    rig = Path(__file__).resolve().parents[2] / "test" / "data" / "basalt_ucm.json"
    cams = ft.readBasaltCalibration(rig)
    # A point in front of both cameras: along the mean optical axis, 2 m from the rig.
    axis = cams[0].R[2] + cams[1].R[2]
    X = (cams[0].center + cams[1].center) / 2 + 2.0 * axis / np.linalg.norm(axis) + np.array([[0.0, 0, 0], [0.1, 0.05, -0.1]])
    tracks = np.stack([ft.projectPoints(X, c) for c in cams], axis=1)
    assert np.all(np.isfinite(tracks))
    obs = write_obs(tmp_path / "obs.csv", tracks)
    out = tmp_path / "p.ply"
    rc, stdout, err = run(["triangulate", "--cameras", rig, "--observations", obs, "--out", out, "--method", "local",
                           "--no-progress"], capsys)
    assert rc == 0, err
    assert "basalt" in stdout
    _, ply = parse_ply(out)
    np.testing.assert_allclose(np.column_stack([ply["x"], ply["y"], ply["z"]]), X, atol=1e-6)


def test_threads_give_the_same_results_as_one_thread(tmp_path, capsys):
    cams = ring_rig(5)
    rig = tmp_path / "rig.json"
    ft.writeOmnidirCalibration(rig, cams)
    X, tracks = synthetic_tracks(cams, P=300, noise=0.5)
    obs = write_obs(tmp_path / "obs.csv", tracks)
    outs = []
    for threads in (1, 2):
        out = tmp_path / f"t{threads}.csv"
        rc, _, err = run(["triangulate", "--cameras", rig, "--observations", obs, "--out", out, "--method", "local",
                          "--threads", threads, "--progress"], capsys)
        assert rc == 0, err
        assert "triangulating" in err and "/300" in err  # the forced tqdm bar, on stderr
        outs.append(out.read_text())
    assert outs[0] == outs[1]


def test_unseen_and_single_view_points_are_reported_not_fatal(rig_files, tmp_path, capsys):
    cams, rig, obs, X, tracks = rig_files
    t = tracks.copy()
    t[0, 1:] = np.nan
    t[0, 0] = ft.projectPoints(X[:1], cams[0])[0]  # seen once: DEGENERATE
    obs2 = write_obs(tmp_path / "obs2.csv", t)
    out = tmp_path / "o.csv"
    rc, stdout, err = run(["triangulate", "--cameras", rig, "--observations", obs2, "--out", out, "--method", "local",
                           "--no-progress"], capsys)
    assert rc == 0, err
    assert "DEGENERATE" in stdout
    with open(out, newline="") as f:
        rows = list(csv.DictReader(f))
    assert rows[0]["status"] == "DEGENERATE" and rows[0]["x"] == "nan"
    ply = tmp_path / "o.ply"
    rc, _, _ = run(["triangulate", "--cameras", rig, "--observations", obs2, "--out", ply, "--method", "local",
                    "--no-progress", "-q"], capsys)
    _, v = parse_ply(ply)
    assert 0 not in v["point_index"] and len(v["x"]) == len(X) - 1


def test_ply_point_id_is_the_users_point_id(rig_files, tmp_path, capsys):
    cams, rig, _, X, tracks = rig_files
    ids = [str(9000 - 7 * k) for k in range(len(X))]  # not the rows: descending, spaced
    obs = write_obs(tmp_path / "ids.csv", tracks, ids)
    out = tmp_path / "ids.ply"
    rc, _, err = run(["triangulate", "--cameras", rig, "--observations", obs, "--out", out, "-q"], capsys)
    assert rc == 0, err
    props, ply = parse_ply(out)
    assert "point_id" in props and "point_index" in props
    row_of = {int(i): k for k, i in enumerate(ids)}
    rows = np.array([row_of[int(i)] for i in ply["point_id"]])
    np.testing.assert_array_equal(rows, ply["point_index"].astype(int))
    np.testing.assert_allclose(np.column_stack([ply["x"], ply["y"], ply["z"]]), X[rows], atol=1e-6)
    # Ids that are not integers: no point_id, a comment says why.
    named = write_obs(tmp_path / "named.csv", tracks, [f"p{k}" for k in range(len(X))])
    rc, _, err = run(["triangulate", "--cameras", rig, "--observations", named, "--out", out, "-q"], capsys)
    assert rc == 0, err
    props, _ = parse_ply(out)
    assert "point_id" not in props and "no point_id property" in Path(out).read_text()


def test_cameras_command_lists_the_rig(rig_files, capsys):
    cams, rig, *_ = rig_files
    rc, out, err = run(["cameras", rig], capsys)
    assert rc == 0, err
    assert f"{len(cams)} camera(s), read as omnidir" in out


# ----------------------------------------------------------------------------- bad input


def bad_cases(tmp_path, rig, obs):
    d = tmp_path
    (d / "header.csv").write_text("point,cam,u,v\n0,0,1,2\n")
    (d / "unknown_cam.csv").write_text("point_id,camera_id,u,v\n0,0,600,400\n0,9,610,410\n")
    (d / "not_numeric.csv").write_text("point_id,camera_id,u,v\n0,0,600,abc\n")
    (d / "short_row.csv").write_text("point_id,camera_id,u,v\n0,0,600\n")
    (d / "twice.csv").write_text("point_id,camera_id,u,v\n0,0,600,400\n0,0,601,400\n")
    (d / "empty.csv").write_text("")
    (d / "header_only.csv").write_text("point_id,camera_id,u,v\n")
    (d / "inf.csv").write_text("point_id,camera_id,u,v\n0,0,inf,400\n")
    (d / "garbage.yaml").write_text("this is not a calibration\n")
    (d / "one_camera.yml").write_text(
        "%YAML:1.0\n---\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
        "   data: [ 400., 0., 320., 0., 400., 240., 0., 0., 1. ]\ndistortion_coefficients: [ 0., 0., 0., 0. ]\nxi: 0.9\n")
    (d / "broken.json").write_text("{ not json")
    (d / "scaramuzza.yaml").write_text("cam0:\n  camera_model: scaramuzza\n  intrinsics: [1, 2, 3, 4]\n"
                                       "  distortion_model: none\n")
    (d / "bal.json").write_text((Path(__file__).resolve().parents[2] / "test" / "data" / "basalt_ucm.json")
                                .read_text().replace('"ucm"', '"bal"'))
    data = Path(__file__).resolve().parents[2] / "test" / "data"
    return {
        "missing cameras": (["--cameras", d / "nope.yml", "--observations", obs], "no such file"),
        "missing observations": (["--cameras", rig, "--observations", d / "nope.csv"], "no such file"),
        "bad header": (["--cameras", rig, "--observations", d / "header.csv"], "bad header"),
        "unknown camera id": (["--cameras", rig, "--observations", d / "unknown_cam.csv"], "unknown camera id 9"),
        "non-numeric pixel": (["--cameras", rig, "--observations", d / "not_numeric.csv"], "not numeric"),
        "short row": (["--cameras", rig, "--observations", d / "short_row.csv"], "fields"),
        "duplicate observation": (["--cameras", rig, "--observations", d / "twice.csv"], "observed twice"),
        "empty file": (["--cameras", rig, "--observations", d / "empty.csv"], "empty file"),
        "no observations": (["--cameras", rig, "--observations", d / "header_only.csv"], "no observations"),
        "non-finite pixel": (["--cameras", rig, "--observations", d / "inf.csv"], "not finite"),
        "unknown calibration format": (["--cameras", d / "garbage.yaml", "--observations", obs], "cannot tell"),
        "kalibr model error": (["--cameras", d / "scaramuzza.yaml", "--observations", obs], "camera_model 'scaramuzza'"),
        "basalt model error": (["--cameras", d / "bal.json", "--observations", obs], "'bal'"),
        "omnidir missing key": (["--cameras", data / "kalibr_chain3.yaml", "--camera-format", "omnidir",
                                 "--observations", obs], "cannot read the omnidir calibration"),
        "broken json": (["--cameras", d / "broken.json", "--observations", obs], "not valid JSON"),
        "one camera": (["--cameras", d / "one_camera.yml", "--observations", obs], "at least two"),
        "camera file is a directory": (["--cameras", d, "--observations", obs], "not a regular file"),
        "max angular error 90": (["--cameras", rig, "--observations", obs, "--max-angular-error", "90"],
                                 "--max-angular-error: TriangulationParams.check: maxAngularError"),
        "negative min triangulation angle": (["--cameras", rig, "--observations", obs, "--min-triangulation-angle",
                                              "-1"], "--min-triangulation-angle"),
    }


@pytest.mark.parametrize("case", [
    "missing cameras", "missing observations", "bad header", "unknown camera id", "non-numeric pixel", "short row",
    "duplicate observation", "empty file", "no observations", "non-finite pixel", "unknown calibration format",
    "kalibr model error", "basalt model error", "omnidir missing key", "broken json", "one camera",
    "camera file is a directory", "max angular error 90", "negative min triangulation angle",
])
def test_bad_input_exits_non_zero_with_one_line_and_no_output(rig_files, tmp_path, capsys, case):
    cams, rig, obs, X, tracks = rig_files
    argv, needle = bad_cases(tmp_path, rig, obs)[case]
    out = tmp_path / "out.ply"
    table = tmp_path / "out.csv"
    rc, stdout, err = run(["triangulate", *argv, "--out", out, "--csv", table, "--no-progress"], capsys)
    assert rc == 1
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("fisheyetri: error: ") and needle in lines[0], lines[0]
    assert not out.exists() and not table.exists()
    assert no_temporaries(tmp_path) == []


def test_bad_output_targets(rig_files, tmp_path, capsys):
    cams, rig, obs, *_ = rig_files
    for target, needle in ((tmp_path / "no" / "such" / "dir" / "p.ply", "does not exist"), (tmp_path, "is a directory")):
        rc, _, err = run(["triangulate", "--cameras", rig, "--observations", obs, "--out", target, "--no-progress"], capsys)
        assert rc == 1 and needle in err and len(err.strip().splitlines()) == 1
    rc, _, err = run(["triangulate", "--cameras", rig, "--observations", obs, "--out", tmp_path / "a.ply", "--csv",
                      tmp_path / "a.ply"], capsys)
    assert rc == 1 and "same file" in err
    rc, _, err = run(["triangulate", "--cameras", rig, "--observations", obs, "--out", tmp_path / "a.ply",
                      "--threads", "0"], capsys)
    assert rc == 1 and "--threads" in err
    assert not (tmp_path / "a.ply").exists()


def test_usage_errors_exit_2(capsys):
    with pytest.raises(SystemExit) as e:
        cli.main(["triangulate", "--cameras", "x"])
    assert e.value.code == 2
    with pytest.raises(SystemExit) as e:
        cli.main(["triangulate", "--cameras", "x", "--observations", "y", "--out", "z", "--method", "magic"])
    assert e.value.code == 2
    capsys.readouterr()


def test_a_failure_while_writing_leaves_no_partial_output_and_keeps_old_files(rig_files, tmp_path, capsys, monkeypatch):
    cams, rig, obs, *_ = rig_files
    out = tmp_path / "points.ply"
    table = tmp_path / "points.csv"
    out.write_text("old ply\n")

    def boom(*args, **kwargs):
        raise OSError(28, "No space left on device", str(table))

    monkeypatch.setattr(ftio, "write_points_csv", boom)  # the PLY is written, then the CSV fails
    rc, _, err = run(["triangulate", "--cameras", rig, "--observations", obs, "--out", out, "--csv", table,
                      "--method", "algebraic", "--no-progress"], capsys)
    assert rc == 1 and "No space left on device" in err
    assert out.read_text() == "old ply\n"  # untouched
    assert not table.exists()
    assert no_temporaries(tmp_path) == []


def test_bad_observations_leave_an_existing_output_untouched(rig_files, tmp_path, capsys):
    cams, rig, obs, *_ = rig_files
    out = tmp_path / "points.ply"
    out.write_text("previous\n")
    (tmp_path / "bad.csv").write_text("point_id,camera_id,u,v\n0,7,1,1\n")
    rc, _, err = run(["triangulate", "--cameras", rig, "--observations", tmp_path / "bad.csv", "--out", out], capsys)
    assert rc == 1 and "unknown camera id 7" in err
    assert out.read_text() == "previous\n"


# ----------------------------------------------------------------------------- installed script


def installed_script():
    exe = Path(sys.executable).parent / "fisheyetri"
    return str(exe) if exe.exists() else shutil.which("fisheyetri")


def test_the_installed_console_script_runs(rig_files, tmp_path):
    script = installed_script()
    cams, rig, obs, X, _ = rig_files
    out = tmp_path / "s.ply"
    cmd = [script] if script else [sys.executable, "-m", "fisheyetri.cli"]
    r = subprocess.run(cmd + ["triangulate", "--cameras", str(rig), "--observations", str(obs), "--out", str(out),
                              "--method", "local"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert out.exists()
    r = subprocess.run(cmd + ["triangulate", "--cameras", str(tmp_path / "missing.yml"), "--observations", str(obs),
                              "--out", str(tmp_path / "t.ply")], capture_output=True, text=True, timeout=120)
    assert r.returncode == 1
    assert r.stderr.strip() == f"fisheyetri: error: {tmp_path / 'missing.yml'}: no such file"
    r = subprocess.run(cmd + ["--version"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and ft.__version__ in r.stdout
    if script is None:
        pytest.skip("the console script is not installed (package not installed by pip); ran python -m fisheyetri.cli")


def test_cameras_command_prints_each_cameras_model_parameters_and_largest_ray_angle(capsys):
    data = Path(__file__).resolve().parents[2] / "test" / "data"
    rc, out, err = run(["cameras", data / "kalibr_ds_rig.yaml"], capsys)
    assert rc == 0, err
    assert "2 camera(s), read as kalibr" in out
    assert "0: DOUBLE_SPHERE fx 158.29 fy 158.27 cx 254.96 cy 256.89 xi -0.172 alpha 0.593 size 512x512" in out
    angle = math.degrees(ft.readKalibrCamchain(data / "kalibr_ds_rig.yaml")[0].maxRayAngle())
    assert f"max ray angle {angle:.1f} deg" in out
    for path, fmt, first in [
        (data / "colmap_cameras.txt", "colmap",
         "CAMERA_ID 1 (index 0): OPENCV_FISHEYE fx 286.6 fy 286.46 cx 422.28 cy 395.22 k1 -0.0068"),
        (data / "colmap_cameras.bin", "colmap", "CAMERA_ID 7 (index 2): OPENCV_FISHEYE fx 285.72"),
        (data / "opencv_calibrate_camera.xml", "opencv", "0: FULL_OPENCV fx 657.467 fy 657.467 cx 319.5 cy 239.5"),
        (data / "camodocal_mei.yaml", "camodocal", "0: UNIFIED fx 820.5 fy 818.25 cx 376 cy 240.5 xi 0.75 k1 -0.3"),
        (data / "basalt_kb4.json", "basalt", "0: OPENCV_FISHEYE fx 286.6"),
    ]:
        for camera_format in ("auto", fmt):
            rc, out, err = run(["cameras", path, "--camera-format", camera_format], capsys)
            assert rc == 0, err
            assert f"read as {fmt}" in out and first in out, out


def test_cameras_command_parses_a_colmap_cameras_file_once(monkeypatch, capsys):
    # The CAMERA_IDs come from the same read as the cameras (the file is parsed once, not once for
    # the cameras and again for their ids); the other formats are read once by readCameras.
    data = Path(__file__).resolve().parents[2] / "test" / "data"
    calls = []
    for name in ("readCameras", "readColmapCameras"):
        real = getattr(ft, name)
        monkeypatch.setattr(ft, name, lambda *a, _real=real, _name=name, **k: calls.append(_name) or _real(*a, **k))
    for path, camera_format in [(data / "colmap_cameras.txt", "auto"), (data / "colmap_cameras.bin", "colmap"),
                                (data / "kalibr_ds_rig.yaml", "auto")]:
        calls.clear()
        rc, out, err = run(["cameras", path, "--camera-format", camera_format], capsys)
        assert rc == 0, err
        assert len(calls) == 1, (path, calls)
    assert "CAMERA_ID 7 (index 2)" in run(["cameras", data / "colmap_cameras.bin"], capsys)[1]


def test_cameras_command_prints_the_models_limit_and_the_images_field_of_view(capsys):
    data = Path(__file__).resolve().parents[2] / "test" / "data"
    rc, out, err = run(["cameras", data / "kalibr_chain3.yaml"], capsys)
    assert rc == 0, err
    # cam2: pinhole fu 458.654 fv 457.296 pu 367.215 pv 248.375, 752x480: the border's angles by hand.
    h = math.degrees(math.atan(367.215 / 458.654) + math.atan((751 - 367.215) / 458.654))
    v = math.degrees(math.atan(248.375 / 457.296) + math.atan((479 - 248.375) / 457.296))
    line = [ln for ln in out.splitlines() if ln.startswith("  2: PINHOLE")][0]
    assert "max ray angle 90.0 deg (the model's limit)" in line
    assert f"image field of view {h:.1f} x {v:.1f} deg" in line, line


def test_cameras_command_reads_opencv_fisheye_files_when_told_the_lens(capsys):
    data = Path(__file__).resolve().parents[2] / "test" / "data"
    rc, out, err = run(["cameras", data / "opencv_fisheye_kd.yml"], capsys)
    assert rc == 1 and "holds 4 values and the file does not say whose they are" in err and "opencv-fisheye" in err
    rc, out, err = run(["cameras", data / "opencv_fisheye_kd.yml", "--camera-format", "opencv-fisheye"], capsys)
    assert rc == 0 and "0: OPENCV_FISHEYE fx 285.72" in out, err
    rc, out, err = run(["cameras", data / "opencv_fisheye_kd.yml", "--camera-format", "opencv"], capsys)
    assert rc == 0 and "0: OPENCV fx 285.72" in out, err


def test_triangulate_reads_a_kalibr_double_sphere_rig(tmp_path, capsys):
    data = Path(__file__).resolve().parents[2] / "test" / "data"
    rig = ft.readKalibrCamchain(data / "kalibr_ds_rig.yaml")
    X = np.array([[0.4, -0.3, 1.2], [-1.06, 1.06, -0.26], [0.1, 0.2, 3.0]])
    obs = tmp_path / "obs.csv"
    with open(obs, "w") as f:
        f.write("point_id,camera_id,u,v\n")
        for v, cam in enumerate(rig):
            for p, uv in enumerate(ft.projectPoints(X, cam)):
                f.write(f"{p},{v},{float(uv[0])!r},{float(uv[1])!r}\n")
    out = tmp_path / "points.csv"
    rc, stdout, err = run(["triangulate", "--cameras", data / "kalibr_ds_rig.yaml", "--observations", obs,
                           "--out", out, "--no-progress"], capsys)
    assert rc == 0, err
    assert "exact (certified globally optimal): 3 of 3" in stdout
    rows = list(csv.DictReader(open(out)))
    got = np.array([[float(r["x"]), float(r["y"]), float(r["z"])] for r in rows])
    np.testing.assert_allclose(got, X, atol=1e-6)


def test_inlier_rule_flag_reaches_the_solver(tmp_path, capsys):
    cams = ring_rig()
    rig = tmp_path / "rig.yml"
    ft.writeOmnidirCalibration(rig, cams)
    X, tracks = synthetic_tracks(cams, noise=0.5, drop=False)
    tracks[:, 1] += [8.0, 3.0]  # camera 1 about 3 degrees off: its cone often still meets the others'
    obs = write_obs(tmp_path / "obs.csv", tracks)
    api = {rule: ft.triangulatePoints(cams, tracks, maxAngularError=math.radians(2.0), inlierRule=code)
           for rule, code in cli.INLIER_RULES.items()}
    # The premise: the two rules keep different views on some of these points.
    assert np.any(api["max-consensus"].inliers != api["at-point"].inliers)
    for rule in ("max-consensus", "at-point", "at-point-msac"):
        out = tmp_path / f"{rule}.csv"
        rc, _, err = run(["triangulate", "--cameras", rig, "--observations", obs, "--out", out, "--no-progress",
                          "--quiet", "--max-angular-error", "2", "--inlier-rule", rule], capsys)
        assert rc == 0, err
        rows = list(csv.DictReader(open(out)))
        got = np.array([[float(r["x"]), float(r["y"]), float(r["z"])] for r in rows])
        np.testing.assert_allclose(got, api[rule].points, rtol=0, atol=1e-9)
    # Without --inlier-rule: at-point-msac, the default (which differs from max-consensus here).
    assert np.any(api["max-consensus"].inliers != api["at-point-msac"].inliers)
    out = tmp_path / "default.csv"
    rc, _, err = run(["triangulate", "--cameras", rig, "--observations", obs, "--out", out, "--no-progress",
                      "--quiet", "--max-angular-error", "2"], capsys)
    assert rc == 0, err
    rows = list(csv.DictReader(open(out)))
    got = np.array([[float(r["x"]), float(r["y"]), float(r["z"])] for r in rows])
    np.testing.assert_allclose(got, api["at-point-msac"].points, rtol=0, atol=1e-9)
    with pytest.raises(SystemExit) as e:
        cli.main(["triangulate", "--cameras", str(rig), "--observations", str(obs), "--out", str(tmp_path / "x.csv"),
                  "--inlier-rule", "largest"])
    assert e.value.code == 2
    assert "invalid choice: 'largest'" in capsys.readouterr().err


def test_max_angular_error_flag_drops_an_outlier_view(tmp_path, capsys):
    cams = ring_rig()
    rig = tmp_path / "rig.yml"
    ft.writeOmnidirCalibration(rig, cams)
    X, tracks = synthetic_tracks(cams, noise=0.5, drop=False)
    tracks[:, 1] += [60.0, 25.0]  # camera 1 is wrong on every point
    obs = write_obs(tmp_path / "obs.csv", tracks)
    errors = {}
    for flag in ([], ["--max-angular-error", "2", "--min-triangulation-angle", "1"]):
        out = tmp_path / f"points{len(flag)}.ply"
        rc, _, err = run(["triangulate", "--cameras", rig, "--observations", obs, "--out", out, "--no-progress",
                          "--quiet", *flag], capsys)
        assert rc == 0, err
        props, v = parse_ply(out)
        errors[len(flag)] = np.median(np.linalg.norm(np.stack([v["x"], v["y"], v["z"]], axis=1) - X, axis=1))
    assert errors[4] < 0.2 * errors[0]
