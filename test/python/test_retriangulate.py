# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""`fisheyetri retriangulate` on a synthetic COLMAP model (colmap_scene.py): OPENCV_FISHEYE
cameras, one of 220 degrees looking sideways (observations beyond 90 degrees from its axis),
OPENCV and SIMPLE_RADIAL, 4 % outlier observations; text and binary; bad models."""

import csv
import os
import sys
from pathlib import Path

import numpy as np
import pytest

import fisheyetri as ft
from fisheyetri import cli
from fisheyetri import colmap_model as cm
from fisheyetri import retriangulate
from fisheyetri.retriangulate import CERTIFICATE_COLUMNS

sys.path.insert(0, str(Path(__file__).resolve().parent))
from colmap_scene import CAMERAS, make_scene, our_camera, with_repeated_images, write_text_model  # noqa: E402

pycolmap = pytest.importorskip("pycolmap")


def run(argv, capsys):
    code = cli.main(argv)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def scene():
    return make_scene(num_points=300, seed=3)


@pytest.fixture(scope="module")
def text_model(scene, tmp_path_factory):
    d = tmp_path_factory.mktemp("model_txt")
    book = write_text_model(scene, str(d))
    return d, book


@pytest.fixture(scope="module")
def binary_model(text_model, tmp_path_factory):
    """The same model as COLMAP's own binary files (pycolmap's writer: an encoder independent of ours)."""
    d = tmp_path_factory.mktemp("model_bin")
    r = pycolmap.Reconstruction()
    r.read_text(str(text_model[0]))
    r.write_binary(str(d))
    for extra in ("rigs.bin", "frames.bin"):  # the classic three-file model
        if (d / extra).exists():
            (d / extra).unlink()
    return d, text_model[1]


@pytest.fixture(scope="module")
def text_run(text_model, tmp_path_factory):
    out = tmp_path_factory.mktemp("out") / "txt"
    code = cli.main(["retriangulate", "--colmap-model", str(text_model[0]), "--out", str(out), "--threads", "2", "-q"])
    assert code == 0
    return out


def read_certificates(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_pycolmap_projection_matches_ours_shifted_by_half_a_pixel_for_the_perspective_models():
    """The pixel convention: COLMAP pixel = fisheyetri pixel + 0.5 (our cameras' cx, cy - 0.5)."""
    rng = np.random.default_rng(1)
    Xc = np.column_stack([rng.uniform(-1, 1, 50), rng.uniform(-1, 1, 50), rng.uniform(2, 4, 50)])
    for cid, model, w, h, params in CAMERAS:
        cam = pycolmap.Camera(model=model, width=w, height=h, params=params)
        theirs = np.asarray(cam.img_from_cam(Xc))
        ours = np.asarray(ft.projectPoints(Xc, our_camera(cid, np.eye(3), np.zeros(3)))).reshape(-1, 2)
        np.testing.assert_allclose(theirs, ours + 0.5, atol=1e-6, err_msg=model)


def test_reader_round_trips_the_text_model_and_agrees_with_pycolmap(text_model):
    d, book = text_model
    m = cm.read_model(str(d))
    r = pycolmap.Reconstruction()
    r.read_text(str(d))
    assert m.format == "text" and m.num_points == r.num_points3D() and m.num_images == r.num_images()
    for k in (0, m.num_points // 2, m.num_points - 1):
        p = r.points3D[int(m.point_ids[k])]
        np.testing.assert_array_equal(m.xyz[k], p.xyz)
        a, b = m.track_start[k], m.track_start[k + 1]
        assert sorted(zip(m.track_image[a:b].tolist(), m.track_p2d[a:b].tolist())) == sorted(
            (e.image_id, e.point2D_idx) for e in p.track.elements)
    for i, img_id in enumerate(m.image_ids.tolist()):
        img = r.images[img_id]
        xy = np.array([p.xy for p in img.points2D])
        np.testing.assert_array_equal(m.p2d_xy[m.p2d_start[i]:m.p2d_start[i + 1]], xy)


def test_binary_reader_gives_the_arrays_of_the_text_reader(text_model, binary_model):
    t = cm.read_model(str(text_model[0]))
    b = cm.read_model(str(binary_model[0]))
    assert b.format == "binary"
    ot, ob = np.argsort(t.point_ids), np.argsort(b.point_ids)
    np.testing.assert_array_equal(t.point_ids[ot], b.point_ids[ob])
    np.testing.assert_array_equal(t.xyz[ot], b.xyz[ob])
    np.testing.assert_array_equal(t.rgb[ot], b.rgb[ob])
    np.testing.assert_array_equal(np.sort(t.image_ids), np.sort(b.image_ids))
    np.testing.assert_array_equal(np.sort(t.p2d_xy, axis=0), np.sort(b.p2d_xy, axis=0))
    ct, cb = cm.cameras_for_images(t), cm.cameras_for_images(b)
    it, ib = np.argsort(t.image_ids), np.argsort(b.image_ids)
    for i, j in zip(it, ib):
        assert ct[i] == cb[j]


def test_binary_writer_reproduces_colmap_s_files_byte_for_byte_when_nothing_changes(binary_model, tmp_path):
    m = cm.read_model(str(binary_model[0]))
    cm.write_model(str(tmp_path), m, np.arange(m.num_points), m.xyz, m.error, np.ones(len(m.track_image), bool))
    for name in ("cameras.bin", "images.bin", "points3D.bin"):
        assert (tmp_path / name).read_bytes() == (binary_model[0] / name).read_bytes(), name


def test_text_writer_round_trips_through_our_reader_when_nothing_changes(text_model, tmp_path):
    m = cm.read_model(str(text_model[0]))
    cm.write_model(str(tmp_path), m, np.arange(m.num_points), m.xyz, m.error, np.ones(len(m.track_image), bool))
    b = cm.read_model(str(tmp_path))
    for name in ("image_ids", "qvec", "tvec", "p2d_start", "p2d_xy", "p2d_point3d", "point_ids", "xyz", "rgb", "error",
                 "track_start", "track_image", "track_p2d"):
        np.testing.assert_array_equal(getattr(b, name), getattr(m, name), err_msg=name)
    assert b.names == m.names


def test_retriangulated_text_model_reads_back_with_pycolmap_and_moves_points_toward_the_truth(scene, text_model, text_run):
    d, book = text_model
    assert sorted(os.listdir(text_run)) == ["cameras.txt", "certificates.csv", "images.txt", "points3D.txt"]
    r = pycolmap.Reconstruction()
    r.read_text(str(text_run))
    used = np.flatnonzero(book["point_id"] >= 0)
    assert r.num_points3D() >= 0.95 * len(used)
    row_of = {int(book["point_id"][p]): p for p in used}
    before, after = [], []
    for pid, p3 in r.points3D.items():
        p = row_of[pid]
        before.append(np.linalg.norm(scene.stored[p] - scene.points[p]))
        after.append(np.linalg.norm(np.asarray(p3.xyz) - scene.points[p]))
        assert p3.track.length() >= 2
        assert 0 <= p3.error < 2.0  # mean reprojection error (px) over the kept observations, noise 0.3 px
    # The stored points are 0.05 off per axis; the re-triangulated ones several times closer.
    assert np.median(after) < 0.3 * np.median(before)
    # ERROR is what pycolmap computes from the written model, for the points that COLMAP can project
    # (its OPENCV_FISHEYE projection is front-hemisphere only: beyond 90 degrees it gives nonsense).
    errors = {pid: p3.error for pid, p3 in r.points3D.items()}
    r.update_point_3d_errors()
    ours = np.array(list(errors.values()))
    recomputed = np.array([r.points3D[pid].error for pid in errors])
    front = recomputed < 100
    assert front.mean() > 0.5 and (~front).sum() > 10
    np.testing.assert_allclose(ours[front], recomputed[front], rtol=1e-6, atol=1e-6)


def _links(model_dir, fmt):
    """{(image_id, point2D_idx): point3D_id} of every linked point2D and the tracks' element set."""
    m = cm.read_model(str(model_dir), fmt)
    linked = {}
    for i, img in enumerate(m.image_ids.tolist()):
        ids = m.p2d_point3d[m.p2d_start[i]:m.p2d_start[i + 1]]
        for k in np.flatnonzero(ids >= 0).tolist():
            linked[(img, k)] = int(ids[k])
    tracks = set(zip(m.track_image.tolist(), m.track_p2d.tolist()))
    return m, linked, tracks


def test_outliers_are_unlinked_and_observations_beyond_90_degrees_kept(scene, text_model, text_run):
    d, book = text_model
    _, linked, tracks = _links(text_run, "text")
    assert set(linked) == tracks  # images and tracks agree
    ids = [im["id"] for im in scene.images]
    key = [(ids[int(i)], int(k)) for i, k in zip(scene.obs_image, book["p2d_idx"])]
    outlier = scene.obs_outlier
    assert outlier.sum() >= 0.03 * len(outlier)
    assert all(key[r] not in linked for r in np.flatnonzero(outlier)), "an outlier stayed linked"
    inl = np.flatnonzero(~outlier)
    kept = np.array([key[r] in linked for r in inl])
    assert kept.mean() > 0.97
    beyond = np.flatnonzero(scene.obs_beyond90 & ~outlier)
    wide = np.isin(scene.obs_image, [i for i, im in enumerate(scene.images) if im["camera_id"] == 1])
    assert len(beyond) >= 50 and scene.obs_beyond90[wide].mean() > 0.25, "the wide camera must see many points beyond 90 degrees"
    kept_beyond = np.array([key[r] in linked for r in beyond])
    assert kept_beyond.mean() > 0.97
    # The point2Ds of no point stay unlinked, their pixels unchanged.
    m_in = cm.read_model(str(d))
    m_out = cm.read_model(str(text_run))
    np.testing.assert_array_equal(m_in.p2d_xy, m_out.p2d_xy)
    assert np.all(m_out.p2d_point3d[m_in.p2d_point3d < 0] == -1)


def test_certificates_csv_is_consistent_with_the_written_model(text_model, text_run):
    rows = read_certificates(text_run / "certificates.csv")
    m_in = cm.read_model(str(text_model[0]))
    m_out = cm.read_model(str(text_run))
    # The historical columns first, then the point record's others (fisheyetri.record).
    assert list(rows[0].keys())[:6] == ["point3D_id", "status", "exact", "cost", "bound", "num_inliers"]
    assert list(rows[0].keys()) == list(CERTIFICATE_COLUMNS)
    assert [int(r["point3D_id"]) for r in rows] == m_in.point_ids.tolist()
    by_id = {int(r["point3D_id"]): r for r in rows}
    kept_len = dict(zip(m_out.point_ids.tolist(), m_out.track_lengths.tolist()))
    for pid, r in by_id.items():
        if pid in kept_len:
            assert r["status"] in ("OK", "NOT_CERTIFIED")
            assert int(r["num_inliers"]) == kept_len[pid]
            assert np.isfinite(float(r["cost"]))
        else:
            assert r["status"] not in ("OK", "NOT_CERTIFIED") or int(r["num_inliers"]) < 2
    exact = np.mean([r["exact"] == "1" for pid, r in by_id.items() if pid in kept_len])
    assert exact > 0.9


def test_binary_in_gives_binary_out_with_the_text_run_s_points(binary_model, text_run, tmp_path, capsys):
    out = tmp_path / "bin_out"
    code, stdout, err = run(["retriangulate", "--colmap-model", str(binary_model[0]), "--out", str(out), "--threads", "1"], capsys)
    assert code == 0, err
    assert sorted(os.listdir(out)) == ["cameras.bin", "certificates.csv", "images.bin", "points3D.bin"]
    for word in ("kept", "changed", "dropped", "exact", "before", "after"):
        assert word in stdout
    r = pycolmap.Reconstruction()
    r.read_binary(str(out))
    t = pycolmap.Reconstruction()
    t.read_text(str(text_run))
    assert set(r.points3D.keys()) == set(t.points3D.keys())  # independent of the format and thread count
    for pid in list(t.points3D.keys())[:50]:
        np.testing.assert_allclose(r.points3D[pid].xyz, t.points3D[pid].xyz, rtol=0, atol=1e-9)
        assert r.points3D[pid].track.length() == t.points3D[pid].track.length()
    # Our binary writer's images.bin equals the input except for the unlinked point3D ids.
    a = cm.read_model(str(binary_model[0]))
    b = cm.read_model(str(out))
    np.testing.assert_array_equal(a.p2d_xy, b.p2d_xy)
    assert np.all((b.p2d_point3d == a.p2d_point3d) | (b.p2d_point3d == -1))


def test_rigs_and_frames_files_are_copied(text_model, tmp_path, capsys):
    src = tmp_path / "with_rigs"
    src.mkdir()
    r = pycolmap.Reconstruction()
    r.read_text(str(text_model[0]))
    r.write_text(str(src))  # pycolmap 4 writes rigs.txt and frames.txt too
    out = tmp_path / "out"
    code, _, err = run(["retriangulate", "--colmap-model", str(src), "--out", str(out), "-q"], capsys)
    assert code == 0, err
    assert (src / "rigs.txt").exists() and (src / "frames.txt").exists()
    for extra in ("rigs.txt", "frames.txt"):
        assert (out / extra).read_bytes() == (src / extra).read_bytes()
    back = pycolmap.Reconstruction()
    back.read_text(str(out))
    assert back.num_points3D() > 0


def test_zero_max_angular_error_keeps_every_observation(text_model, tmp_path, capsys):
    out = tmp_path / "all"
    code, _, err = run(["retriangulate", "--colmap-model", str(text_model[0]), "--out", str(out),
                        "--max-angular-error", "0", "-q"], capsys)
    assert code == 0, err
    m_in, m_out = cm.read_model(str(text_model[0])), cm.read_model(str(out))
    kept = np.isin(m_in.point_ids, m_out.point_ids)
    assert kept.mean() > 0.95
    assert np.array_equal(m_out.track_lengths, m_in.track_lengths[kept])


def test_an_observation_outside_its_lens_model_is_unlinked_without_taking_its_point(text_model, tmp_path, capsys):
    import shutil

    src = tmp_path / "outside"
    shutil.copytree(text_model[0], src)
    m = cm.read_model(str(src))
    wide = np.flatnonzero(m.image_camera_ids == 1)
    lengths = m.track_lengths[m.track_point_index()]
    e = int(np.flatnonzero(np.isin(m.track_image_index, wide) & (lengths >= 4))[0])
    img, k, pid = int(m.track_image_index[e]), int(m.track_p2d[e]), int(m.point_ids[m.track_point_index()[e]])
    lines = (src / "images.txt").read_text().splitlines()
    data = [i for i, s in enumerate(lines) if s and not s.startswith("#")]
    tok = lines[data[2 * img + 1]].split()
    tok[3 * k], tok[3 * k + 1] = "-150.0", "-150.0"  # 920 px from the centre: beyond d(180 degrees) of camera 1
    lines[data[2 * img + 1]] = " ".join(tok)
    (src / "images.txt").write_text("\n".join(lines) + "\n")
    out = tmp_path / "out"
    code, stdout, err = run(["retriangulate", "--colmap-model", str(src), "--out", str(out)], capsys)
    assert code == 0, err
    assert "1 outside their camera's valid region" in stdout
    m_out = cm.read_model(str(out))
    assert pid in m_out.point_ids.tolist()
    i = m_out.p2d_start[img] + k
    assert m_out.p2d_point3d[i] == -1


def test_low_parallax_points_are_dropped_and_their_observations_unlinked(text_model, tmp_path, capsys):
    out = tmp_path / "parallax"
    code, _, err = run(["retriangulate", "--colmap-model", str(text_model[0]), "--out", str(out),
                        "--min-triangulation-angle", "60", "-q"], capsys)
    assert code == 0, err
    rows = read_certificates(out / "certificates.csv")
    low = {int(r["point3D_id"]) for r in rows if r["status"] == "LOW_PARALLAX"}
    assert len(low) > 0.2 * len(rows)
    _, linked, tracks = _links(out, "text")
    assert set(linked) == tracks
    kept = set(cm.read_model(str(out)).point_ids.tolist())
    assert kept.isdisjoint(low) and not (set(linked.values()) & low)


def test_a_model_without_points_gives_a_model_without_points(text_model, tmp_path, capsys):
    """Text and binary: every point2D unlinked, points3D empty; the output is still a COLMAP model."""
    src = tmp_path / "empty_txt"
    src.mkdir()
    r = pycolmap.Reconstruction()
    r.read_text(str(text_model[0]))
    for pid in list(r.points3D.keys()):
        r.delete_point3D(pid)
    r.write_text(str(src))
    (tmp_path / "empty_bin").mkdir()
    r.write_binary(str(tmp_path / "empty_bin"))
    for fmt in ("txt", "bin"):
        out = tmp_path / f"out_{fmt}"
        code, stdout, err = run(["retriangulate", "--colmap-model", str(tmp_path / f"empty_{fmt}"), "--out", str(out)], capsys)
        assert code == 0, err
        assert "0 points" in stdout
        back = pycolmap.Reconstruction()
        back.read(str(out))
        assert back.num_points3D() == 0 and back.num_images() == r.num_images()
        header = (out / "certificates.csv").read_text()
        assert header.startswith("point3D_id,status,exact,cost,bound,num_inliers,")
        assert header == ",".join(CERTIFICATE_COLUMNS) + "\n"


def _corrupt(kind, text_dir, bin_dir, d):
    """A bad model folder of the given kind and the text the one-line error must hold."""
    import shutil

    if kind.startswith("binary"):
        shutil.copytree(bin_dir, d)
    else:
        shutil.copytree(text_dir, d)
    if kind == "missing file":
        os.unlink(d / "points3D.txt")
        return "points3D.txt: no such file"
    if kind == "not a folder":
        return "no such model folder"
    if kind == "a folder in place of a file":
        os.unlink(d / "points3D.txt")
        (d / "points3D.txt").mkdir()
        return "points3D.txt: not a regular file"
    if kind == "garbage bytes in images.txt":
        (d / "images.txt").write_bytes(bytes((i * 7919 + 13) % 256 for i in range(4096)))
        return "images.txt: contains NUL bytes"
    if kind == "binary truncated points3D":
        b = (d / "points3D.bin").read_bytes()
        (d / "points3D.bin").write_bytes(b[: len(b) // 2 + 3])
        return "points3D.bin: truncated"
    if kind == "binary truncated images":
        b = (d / "images.bin").read_bytes()
        (d / "images.bin").write_bytes(b[: len(b) - 100])
        return "images.bin: truncated"
    if kind == "binary huge count":
        b = bytearray((d / "points3D.bin").read_bytes())
        b[:8] = (2**62).to_bytes(8, "little")
        (d / "points3D.bin").write_bytes(bytes(b))
        return "points3D.bin: truncated or corrupt"
    if kind == "binary unknown camera model":
        b = bytearray((d / "cameras.bin").read_bytes())
        b[12:16] = (99).to_bytes(4, "little")
        (d / "cameras.bin").write_bytes(bytes(b))
        return "MODEL_ID 99"
    lines = (d / "points3D.txt").read_text().splitlines()
    data = [i for i, s in enumerate(lines) if s and not s.startswith("#")]
    tok = lines[data[0]].split()
    if kind == "track names an unknown image":
        tok[8] = "99999"
        lines[data[0]] = " ".join(tok)
        (d / "points3D.txt").write_text("\n".join(lines) + "\n")
        return "IMAGE_ID 99999"
    if kind == "track and image disagree":
        tok[0] = str(10**6)  # the images still name the old id
        lines[data[0]] = " ".join(tok)
        (d / "points3D.txt").write_text("\n".join(lines) + "\n")
        return "has POINT3D_ID"
    if kind == "duplicate point id":
        lines.append(lines[data[0]])
        (d / "points3D.txt").write_text("\n".join(lines) + "\n")
        return "occurs twice"
    if kind == "non-numeric field":
        tok[2] = "abc"
        lines[data[0]] = " ".join(tok)
        (d / "points3D.txt").write_text("\n".join(lines) + "\n")
        return "'abc' is not a number"
    if kind == "colour out of range":
        t2 = lines[data[1]].split()
        t2[6] = "300"  # B of the second point
        lines[data[1]] = " ".join(t2)
        (d / "points3D.txt").write_text("\n".join(lines) + "\n")
        return f"points3D.txt:{data[1] + 1}: R G B 300 is not an integer in [0, 255]"
    if kind == "odd track":
        lines[data[0]] = " ".join(tok[:-1])
        (d / "points3D.txt").write_text("\n".join(lines) + "\n")
        return "fields"
    if kind == "image names an unknown camera":
        il = (d / "images.txt").read_text().splitlines()
        k = next(i for i, s in enumerate(il) if s and not s.startswith("#"))
        t = il[k].split()
        t[8] = "77"
        il[k] = " ".join(t)
        (d / "images.txt").write_text("\n".join(il) + "\n")
        return "CAMERA_ID 77"
    if kind == "images but no camera":  # found by the py_colmap_model fuzz target: an IndexError before
        cl = (d / "cameras.txt").read_text().splitlines()
        (d / "cameras.txt").write_text("\n".join(s for s in cl if s.startswith("#")) + "\n")
        return "which " + str(d / "cameras.txt") + " does not hold"
    if kind == "camera id past int64":  # found by the py_colmap_model fuzz target: an OverflowError before
        cl = (d / "cameras.txt").read_text().splitlines()
        k = next(i for i, s in enumerate(cl) if s and not s.startswith("#"))
        t = cl[k].split()
        t[0] = "6" * 130
        cl[k] = " ".join(t)
        (d / "cameras.txt").write_text("\n".join(cl) + "\n")
        return "CAMERA_ID '" + "6" * 40 + "' is not an integer in [0, 4294967295]"
    raise AssertionError(kind)


BAD_MODELS = ["missing file", "not a folder", "a folder in place of a file", "garbage bytes in images.txt", "binary truncated points3D", "binary truncated images", "binary huge count",
              "binary unknown camera model", "track names an unknown image", "track and image disagree",
              "duplicate point id", "non-numeric field", "colour out of range", "odd track", "image names an unknown camera",
              "images but no camera", "camera id past int64"]


@pytest.mark.parametrize("kind", BAD_MODELS)
def test_bad_colmap_model_is_a_one_line_error_and_writes_no_output(kind, text_model, binary_model, tmp_path, capsys):
    d = tmp_path / "bad"
    needle = _corrupt(kind, text_model[0], binary_model[0], d)
    if kind == "not a folder":
        import shutil

        shutil.rmtree(d)
    out = tmp_path / "out"
    code, _, err = run(["retriangulate", "--colmap-model", str(d), "--out", str(out), "-q"], capsys)
    assert code == 1
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("fisheyetri: error: "), err
    assert needle in lines[0] and str(d) in lines[0], lines[0]
    # The row of doc/bad_inputs.md quotes this message.
    from test_bad_inputs_catalogue import assert_row_quotes

    assert_row_quotes(f"test_bad_colmap_model_is_a_one_line_error_and_writes_no_output[{kind}]", lines[0])
    assert not out.exists()
    assert [p for p in os.listdir(tmp_path) if p.startswith(".out")] == []


def test_bad_retriangulate_targets_and_settings_exit_1(text_model, tmp_path, capsys):
    f = tmp_path / "file"
    f.write_text("x")
    cases = [
        (["--out", str(text_model[0])], "is the input model folder"),
        (["--out", str(f)], "is not a folder"),
        (["--out", str(tmp_path / "no" / "such")], "does not exist"),
        (["--out", str(tmp_path / "o"), "--max-angular-error", "95"], "--max-angular-error"),
        (["--out", str(tmp_path / "o"), "--threads", "0"], "--threads"),
    ]
    for extra, needle in cases:
        code, _, err = run(["retriangulate", "--colmap-model", str(text_model[0]), *extra, "-q"], capsys)
        assert code == 1 and needle in err and len(err.strip().splitlines()) == 1, (extra, err)
    assert not (tmp_path / "o").exists()


def test_an_existing_output_folder_gets_its_files_replaced(text_model, tmp_path, capsys):
    out = tmp_path / "existing"
    out.mkdir()
    (out / "points3D.txt").write_text("old")
    (out / "keep.me").write_text("mine")
    code, _, err = run(["retriangulate", "--colmap-model", str(text_model[0]), "--out", str(out), "-q"], capsys)
    assert code == 0, err
    assert (out / "keep.me").read_text() == "mine"
    assert (out / "points3D.txt").read_text() != "old"
    assert [p for p in os.listdir(tmp_path) if p.startswith(".existing")] == []


def test_inlier_rule_flag_reaches_the_solve_and_at_point_never_keeps_more_inliers(text_model, text_run, tmp_path,
                                                                                   capsys, monkeypatch):
    seen = []
    solve = ft.triangulateObservations

    def recording(*args, **kwargs):
        seen.append(kwargs.get("inlierRule"))
        return solve(*args, **kwargs)

    monkeypatch.setattr(ft, "triangulateObservations", recording)
    out = tmp_path / "at"
    code, _, err = run(["retriangulate", "--colmap-model", str(text_model[0]), "--out", str(out),
                        "--inlier-rule", "at-point", "--threads", "2", "-q"], capsys)
    assert code == 0, err
    assert seen == [ft.INLIERS_AT_POINT]
    code, _, err = run(["retriangulate", "--colmap-model", str(text_model[0]), "--out", str(tmp_path / "mc"),
                        "--inlier-rule", "max-consensus", "-q"], capsys)
    assert code == 0, err
    assert seen == [ft.INLIERS_AT_POINT, ft.INLIERS_MAX_CONSENSUS]
    code, _, err = run(["retriangulate", "--colmap-model", str(text_model[0]), "--out", str(tmp_path / "df"), "-q"],
                       capsys)
    assert code == 0, err
    assert seen == [ft.INLIERS_AT_POINT, ft.INLIERS_MAX_CONSENSUS, ft.INLIERS_AT_POINT_MSAC]  # the default
    monkeypatch.undo()
    assert (tmp_path / "df" / "certificates.csv").read_text() == (text_run / "certificates.csv").read_text()
    certs_at = read_certificates(out / "certificates.csv")
    certs_default = read_certificates(tmp_path / "mc" / "certificates.csv")  # the former default, max-consensus
    n_at = np.array([int(r["num_inliers"]) for r in certs_at])
    n_default = np.array([int(r["num_inliers"]) for r in certs_default])
    kept = np.array([r["status"] in ("OK", "NOT_CERTIFIED") for r in certs_at])
    assert np.all(n_at[kept] <= n_default[kept])


def test_summary_unlinked_causes_add_up_and_moved_points_name_the_parallax_setting(text_model, tmp_path, capsys):
    out = tmp_path / "summary"
    code, stdout, err = run(["retriangulate", "--colmap-model", str(text_model[0]), "--out", str(out)], capsys)
    assert code == 0, err
    line = [s for s in stdout.splitlines() if s.strip().startswith("unlinked")][0]
    total = int(line.split()[1])
    causes = line.split(": ", 1)[1].split(" + ")
    assert "outliers of kept points" in causes[0] and "of dropped points" in causes[1]
    assert sum(int(c.split()[0]) for c in causes) == total, line
    # The unlinked count is what the output model says: input track elements minus linked ones.
    m_in, m_out = cm.read_model(str(text_model[0])), cm.read_model(str(out))
    assert total == len(m_in.track_image) - len(m_out.track_image)
    # Moved points, recomputed from the two models: shift > 1% of the distance to the nearest linked centre.
    R = cm.quaternion_to_rotation(m_in.qvec)
    centres = -np.einsum("nji,nj->ni", R, m_in.tvec)
    old = dict(zip(m_in.point_ids.tolist(), m_in.xyz))
    moved = 0
    for k, pid in enumerate(m_out.point_ids.tolist()):
        imgs = m_out.track_image_index[m_out.track_start[k]:m_out.track_start[k + 1]]
        depth = np.min(np.linalg.norm(old[pid] - centres[imgs], axis=1))
        moved += np.linalg.norm(m_out.xyz[k] - old[pid]) > 0.01 * depth
    mline = [s for s in stdout.splitlines() if s.strip().startswith("moved > 1% of their depth")][0]
    assert int(mline.split()[6]) == moved, mline
    if moved:
        assert "median triangulation angle" in mline and "--min-triangulation-angle" in mline


def test_moved_points_note_explains_low_parallax_only_when_the_median_angle_is_low():
    low, high = retriangulate._moved_note(12, 0.8), retriangulate._moved_note(12, 40.0)
    assert "median triangulation angle 0.8 deg: at low parallax a point moves along its rays" in low
    assert "median triangulation angle 40 deg; --min-triangulation-angle drops low-parallax points" in high
    assert "--min-triangulation-angle" in low and retriangulate._moved_note(0, float("nan")) == ""


def _linked_rows(scene, book, out_dir):
    """(M,) True where the scene's observation row is linked in the written model."""
    m = cm.read_model(str(out_dir))
    index_of = {int(i): k for k, i in enumerate(m.image_ids)}
    ids = [im["id"] for im in scene.images]
    return np.array([m.p2d_point3d[m.p2d_start[index_of[ids[int(i)]]] + int(k)] >= 0
                     for i, k in zip(scene.obs_image, book["p2d_idx"])])


def _point_errors(scene, book, out_dir, rows_of_points):
    """Distance to the truth of the written points of the given point rows (NaN where dropped)."""
    m = cm.read_model(str(out_dir))
    xyz = dict(zip(m.point_ids.tolist(), m.xyz))
    return np.array([np.linalg.norm(xyz[int(book["point_id"][p])] - scene.points[p])
                     if int(book["point_id"][p]) in xyz else np.nan for p in rows_of_points])


@pytest.mark.parametrize("max_error", ["2", "0"])
def test_a_repeated_image_keeps_its_observation_that_fits_and_the_point_moves_closer_to_the_truth(
        scene, tmp_path, capsys, max_error):
    """The second observation of a repeated image is the good one, the first 8-40 px off (inside and
    outside the 2-degree threshold; at 0, no consensus, the lower residual decides): the good one is
    linked, the bad one not, and the points are closer to the truth than when the first is kept (the
    model holding only the bad observation, which is what keep-first solves)."""
    dup, pairs = with_repeated_images(scene, bad_first=True)
    assert len(pairs) >= 30
    d = tmp_path / "dup"
    book = write_text_model(dup, str(d))
    out = tmp_path / "out"
    code, stdout, err = run(["retriangulate", "--colmap-model", str(d), "--out", str(out),
                             "--max-angular-error", max_error, "--threads", "2"], capsys)
    assert code == 0, err
    linked = _linked_rows(dup, book, out)
    good, bad = pairs[:, 0], pairs[:, 1]
    assert not np.any(linked[good] & linked[bad])  # one observation per image
    assert linked[good].mean() >= 0.95, linked[good].mean()
    # keep-first's input: the same model with the good observations removed
    first_only = np.ones(len(dup.obs_point), bool)
    first_only[good] = False
    from dataclasses import replace

    f_scene = replace(dup, obs_point=dup.obs_point[first_only], obs_image=dup.obs_image[first_only],
                      obs_xy=dup.obs_xy[first_only], obs_outlier=dup.obs_outlier[first_only],
                      obs_beyond90=dup.obs_beyond90[first_only])
    fd = tmp_path / "first"
    f_book = write_text_model(f_scene, str(fd))
    f_out = tmp_path / "f_out"
    code, _, err = run(["retriangulate", "--colmap-model", str(fd), "--out", str(f_out),
                        "--max-angular-error", max_error, "--threads", "2", "-q"], capsys)
    assert code == 0, err
    points = dup.obs_point[good]
    ours = _point_errors(dup, book, out, points)
    first = _point_errors(f_scene, f_book, f_out, points)
    both = np.isfinite(ours) & np.isfinite(first)
    assert both.mean() > 0.9
    assert np.median(ours[both]) < 0.9 * np.median(first[both]), (np.median(ours[both]), np.median(first[both]))
    print(f"median distance to the truth: {np.median(ours[both]):.4g} (chosen) vs {np.median(first[both]):.4g} "
          f"(first kept); mean {np.mean(ours[both]):.4g} vs {np.mean(first[both]):.4g}")
    assert np.mean(ours[both]) < 0.9 * np.mean(first[both])
    # The summary: the pairs decided and changed, and the unlinked causes still add up.
    line = [s for s in stdout.splitlines() if s.strip().startswith("unlinked")][0]
    causes = line.split(": ", 1)[1].split(" + ")
    assert sum(int(c.split()[0]) for c in causes) == int(line.split()[1]), line
    assert f"{len(pairs)} repeated images in a track" in line
    rline = [s for s in stdout.splitlines() if s.strip().startswith("repeated images decided")][0]
    assert int(rline.split()[3]) == len(pairs), rline
    changed = int(rline.split("; ")[1].split()[0])
    assert changed == int(linked[good].sum()), rline
    # --repeated-images first: the former rule, the same points as the model holding only the first.
    k_out = tmp_path / "k_out"
    code, stdout, err = run(["retriangulate", "--colmap-model", str(d), "--out", str(k_out), "--repeated-images", "first",
                             "--max-angular-error", max_error, "--threads", "2"], capsys)
    assert code == 0, err
    assert "the first observation of each image kept (--repeated-images first)" in stdout
    k_linked = _linked_rows(dup, book, k_out)
    assert not np.any(k_linked[good])
    np.testing.assert_allclose(_point_errors(dup, book, k_out, points), first, rtol=1e-9, atol=1e-12)


def test_a_repeated_image_whose_first_observation_fits_keeps_the_first(scene, tmp_path, capsys):
    dup, pairs = with_repeated_images(scene, bad_first=False)
    d = tmp_path / "dup"
    book = write_text_model(dup, str(d))
    out = tmp_path / "out"
    code, stdout, err = run(["retriangulate", "--colmap-model", str(d), "--out", str(out)], capsys)
    assert code == 0, err
    linked = _linked_rows(dup, book, out)
    assert linked[pairs[:, 0]].mean() >= 0.95 and not np.any(linked[pairs[:, 1]])
    rline = [s for s in stdout.splitlines() if s.strip().startswith("repeated images decided")][0]
    assert int(rline.split("; ")[1].split()[0]) == 0, rline


def test_an_unknown_repeated_images_rule_is_refused(text_model):
    m = cm.read_model(str(text_model[0]))
    with pytest.raises(ValueError, match="repeated_images must be 'best' or 'first', got 'last'"):
        retriangulate.retriangulate_model(m, int(ft.METHOD_AUTO), repeated_images="last")


@pytest.mark.parametrize("outside", [2, "all but one", "all"])
def test_a_point_with_pixels_outside_its_lens_gets_the_solve_of_its_lifting_observations_alone(text_model, outside):
    """The retriangulation lifts pixels in its solve (a pixel's status comes back as viewStatus): a point
    with pixels outside their lens model is solved again without them, and its result, every record
    column, is the one of a solve on the lifting observations alone (one left: that solve's DEGENERATE;
    none: the record's defaults, a point that was never solved)."""
    from dataclasses import replace

    from fisheyetri import record
    from fisheyetri.cli_settings import triangulation_settings

    m = cm.read_model(str(text_model[0]))
    point_of, image_of = m.track_point_index(), m.track_image_index
    wide = np.isin(image_of, np.flatnonzero(m.image_camera_ids == 1))
    lengths = m.track_lengths[point_of]
    p = int(point_of[np.flatnonzero(wide & (lengths >= 5))[0]])
    rows = np.flatnonzero(point_of == p)
    far = {2: rows[wide[rows]][:2], "all but one": rows[1:], "all": rows}[outside]
    if outside == 2 and len(far) < 2:
        far = rows[:2]
    xy = m.p2d_xy.copy()
    xy[m.track_flat[far]] = -150.0  # beyond d(180 degrees) of camera 1; off every image of the others
    m2 = replace(m, p2d_xy=xy)
    r = retriangulate.retriangulate_model(m2, int(ft.METHOD_AUTO))
    cams = cm.cameras_for_images(m2)
    assert r.outside == len(far)
    assert not r.solved[far].any() and not r.linked[far].any()
    assert r.solved[np.setdiff1d(rows, far)].all()
    keep = np.setdiff1d(rows, far)
    s = triangulation_settings(2.0, 0.0, int(ft.INLIERS_AT_POINT_MSAC))
    if len(keep):
        b = ft.triangulateObservations(cams, point_of[keep], image_of[keep].astype(np.int32),
                                       m2.p2d_xy[m.track_flat[keep]] - 0.5, None, method=int(ft.METHOD_AUTO), **s)
        want = {c: v[0] for c, v in record.point_columns(b).items()}
        assert r.xyz[p].tobytes() == np.asarray(b.points)[0].tobytes()
        assert int(r.num_inliers[p]) == int(b.numInliers[0]) and int(r.status[p]) == int(b.status[0])
        assert (int(r.status[p]) == int(ft.STATUS_DEGENERATE)) == (len(keep) == 1)
    else:
        want = {c: v[0] for c, v in record.defaults(1).items()}
        assert int(r.status[p]) == int(ft.STATUS_DEGENERATE) and p not in r.keep
    for c, v in want.items():
        if c != "solver_solve_time":
            assert np.asarray(r.columns[c][p]).tobytes() == np.asarray(v, dtype=r.columns[c].dtype).tobytes(), c


@pytest.mark.parametrize("top", [5, 65535, 65536, 2 ** 32 - 1, 2 ** 32, 2 ** 40])
def test_the_stable_sort_of_small_integers_is_numpy_s_stable_argsort(top):
    rng = np.random.default_rng(top % 1000)
    for a in (rng.integers(0, top + 1, 5000), np.r_[top, 0, top, 0, 1], rng.integers(0, 3, 1000) * top):
        a = a.astype(np.int64)
        assert np.array_equal(retriangulate._stable_argsort_small(a), np.argsort(a, kind="stable"))
    assert np.array_equal(retriangulate._stable_argsort_small(np.array([3, -1, 3, 2])), [1, 3, 0, 2])
    assert len(retriangulate._stable_argsort_small(np.zeros(0, np.int64))) == 0
