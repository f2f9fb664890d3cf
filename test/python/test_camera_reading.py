# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Camera reading through one dispatcher: ft.readCameras reports the format it read (and the CLI
uses it), COLMAP's cameras come from C++ from a path or from bytes (no temporary file), the COLMAP
model table is the C++ one, and error text reaches one line through one helper."""

import builtins
import os
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest

import fisheyetri as ft
from fisheyetri import cli
from fisheyetri import colmap_model as cm
from fisheyetri.errors import one_line

DATA = Path(__file__).resolve().parents[2] / "test" / "data"
sys.path.insert(0, str(Path(__file__).resolve().parent))

from colmap_scene import make_scene, write_text_model  # noqa: E402

# Every calibration file under test/data, with its format and that format's own reader.
SAMPLES = {
    "basalt_ds_alpha0.json": "basalt", "basalt_eucm_beta1.json": "basalt", "basalt_eucm_beta_not1.json": "basalt",
    "basalt_kb4.json": "basalt", "basalt_ucm.json": "basalt", "euroc_ds_calib.json": "basalt",
    "euroc_eucm_calib.json": "basalt", "t265_kb4_calib.json": "basalt", "tumvi_512_ds_calib.json": "basalt",
    "tumvi_512_eucm_calib.json": "basalt", "camodocal_mei.yaml": "camodocal", "colmap_cameras.bin": "colmap",
    "colmap_cameras.txt": "colmap", "kalibr_chain3.yaml": "kalibr", "kalibr_ds_rig.yaml": "kalibr",
    "kalibr_pinhole_equidistant.yaml": "kalibr",
    "omnidir_calib_rvecs_tvecs.yml": "omnidir", "omnidir_rig.xml": "omnidir",
    "opencv_calibrate_camera.xml": "opencv", "vins_fusion_config.yaml": "vins",
}
READERS = {
    "basalt": ft.readBasaltCalibration, "camodocal": lambda p: [ft.readCamodocalCamera(p)],
    "colmap": lambda p: list(ft.readColmapCameras(p).values()), "kalibr": ft.readKalibrCamchain,
    "omnidir": ft.readOmnidirCalibration, "opencv": lambda p: ft.readOpenCVCalibration(p, "auto"),
    "vins": ft.readVinsFusionConfig,
}


def test_every_calibration_file_under_test_data_is_listed():
    calibrations = {p.name for p in DATA.iterdir() if p.suffix in (".json", ".yaml", ".yml", ".xml", ".txt", ".bin")}
    # Those two are detected and refused by their reader (below): ambiguous, and single entries without cam0.
    assert calibrations - {"opencv_fisheye_kd.yml", "kalibr_wiki_example_omni_radtan.yaml"} == set(SAMPLES)


@pytest.mark.parametrize("name", sorted(SAMPLES))
def test_read_cameras_reports_the_format_of_each_sample_file_and_reads_with_its_reader(name):
    path = DATA / name
    fmt = SAMPLES[name]
    cams, read_as = ft.readCameras(path, return_format=True)
    assert read_as == fmt == ft.detectCalibrationFormat(path)
    assert cams == READERS[fmt](path)
    assert ft.readCameras(path) == cams  # the one-argument form, unchanged
    named, named_as = ft.readCameras(path, fmt, return_format=True)
    assert named == cams and named_as == fmt
    # The CLI reads through it: the same cameras and format.
    assert cli.read_cameras(str(path)) == (cams, fmt)
    assert cli.read_cameras(str(path), fmt) == (cams, fmt)


def test_read_cameras_error_names_the_format_whose_reader_failed(tmp_path):
    with pytest.raises(ft.error, match="does not say whose they are") as e:
        ft.readCameras(DATA / "opencv_fisheye_kd.yml")
    assert e.value.format == "opencv"
    with pytest.raises(ft.error, match="missing key 'cam0'") as e:
        ft.readCameras(DATA / "kalibr_wiki_example_omni_radtan.yaml")
    assert e.value.format == "kalibr"
    garbage = tmp_path / "garbage.yaml"
    garbage.write_text("this is not a calibration\n")
    with pytest.raises(ft.error, match="cannot tell the calibration format") as e:
        ft.readCameras(garbage, return_format=True)
    assert e.value.format == ""
    with pytest.raises(ft.error, match="format 'yaml' is not one of auto, omnidir"):
        ft.readCameras(garbage, "yaml")
    with pytest.raises(ft.error, match="format must be a str"):
        ft.readCameras(garbage, 3)
    # The named lens of OpenCV files.
    assert ft.readCameras(DATA / "opencv_fisheye_kd.yml", "opencv-fisheye", return_format=True)[1] == "opencv-fisheye"
    assert ft.readCameras(DATA / "opencv_fisheye_kd.yml", "opencv")[0].model == "OPENCV"


def test_cli_messages_of_the_dispatcher(tmp_path):
    garbage = tmp_path / "garbage.yaml"
    garbage.write_text("this is not a calibration\n")
    cases = [
        (garbage, "auto", f"readCameras: {garbage}: cannot tell the calibration format"),
        (DATA / "kalibr_chain3.yaml", "omnidir", f"cannot read the omnidir calibration: readOmnidirCalibration: "
                                                 f"{DATA / 'kalibr_chain3.yaml'}: "),
        (DATA / "opencv_fisheye_kd.yml", "auto", "cannot read the opencv calibration: readOpenCVCalibration: "),
    ]
    for path, fmt, start in cases:
        with pytest.raises(cli.InputError) as e:
            cli.read_cameras(str(path), fmt)
        assert str(e.value).startswith(start), str(e.value)
    with pytest.raises(cli.InputError) as e:
        cli.read_cameras(str(garbage))
    assert str(e.value).endswith("; use --camera-format")
    broken = tmp_path / "broken.json"
    broken.write_text("{ not json")
    other = tmp_path / "other.json"
    other.write_text('{"foo": 1}')
    for path, needle in ((broken, f"{broken}: not valid JSON ("),
                         (other, f"{other}: JSON without 'value0' (basalt) or 'camera_matrix' (cv::omnidir)")):
        with pytest.raises(cli.InputError, match="use --camera-format") as e:
            cli.read_cameras(str(path))
        assert needle in str(e.value)


def test_a_newline_in_a_file_name_is_escaped_on_the_one_error_line(tmp_path, capsys):
    odd = tmp_path / "bad\nname.yaml"
    odd.write_text("this is not a calibration\n")
    rc = cli.main(["cameras", str(odd)])
    err = capsys.readouterr().err
    assert rc == 1 and len(err.strip().splitlines()) == 1, err
    assert "bad\\nname.yaml: cannot tell the calibration format" in err, err
    assert one_line(ValueError("a\r\nb")) == "a\\r\\nb" and one_line(one_line("a\nb")) == "a\\nb"


@pytest.mark.parametrize("name", ["colmap_cameras.bin", "colmap_cameras.txt"])
def test_colmap_cameras_from_bytes_equal_those_from_the_path(name, tmp_path):
    path = DATA / name
    data = path.read_bytes()
    from_path = ft.readColmapCameras(path)
    for buffer in (data, bytearray(data), memoryview(data)):
        got = ft.readColmapCamerasFromBuffer(buffer, str(path))
        assert list(got) == list(from_path) and list(got.values()) == list(from_path.values())
    # A file with a stray line: the same message, the name in the place of the path.
    cut = tmp_path / name
    cut.write_bytes(data + b"\nx")
    with pytest.raises(ft.error) as from_file:
        ft.readColmapCameras(cut)
    with pytest.raises(ft.error) as from_bytes:
        ft.readColmapCamerasFromBuffer(data + b"\nx", str(cut))
    assert str(from_bytes.value) == str(from_file.value) and str(cut) in str(from_file.value)
    with pytest.raises(ft.error, match="buffer must be bytes"):
        ft.readColmapCamerasFromBuffer(str(path))


def test_colmap_model_table_is_the_cpp_readers():
    table = ft.colmapCameraModels()
    assert [t[0] for t in table] == list(range(18))
    assert cm.MODEL_PARAM_COUNTS == {i: (name, n) for i, name, n, _ in table}
    assert table[5] == (5, "OPENCV_FISHEYE", 8, "OPENCV_FISHEYE")
    assert table[8] == (8, "SIMPLE_RADIAL_FISHEYE", 4, "OPENCV_FISHEYE")
    assert table[10] == (10, "THIN_PRISM_FISHEYE", 12, None)
    assert table[17] == (17, "EQUIRECTANGULAR", 2, "EQUIRECTANGULAR")
    # The reader follows the table: a cameras.txt line of each supported model reads as its model.
    lines = {"SIMPLE_PINHOLE": "300 320 240", "PINHOLE": "300 300 320 240", "SIMPLE_RADIAL": "300 320 240 0",
             "RADIAL": "300 320 240 0 0", "OPENCV": "300 300 320 240 0 0 0 0",
             "OPENCV_FISHEYE": "300 300 320 240 0 0 0 0", "FULL_OPENCV": "300 300 320 240" + " 0" * 8,
             "FOV": "300 300 320 240 0.5", "SIMPLE_RADIAL_FISHEYE": "300 320 240 0", "RADIAL_FISHEYE": "300 320 240 0 0",
             "SIMPLE_FISHEYE": "300 320 240", "FISHEYE": "300 300 320 240", "EUCM": "300 300 320 240 0.5 1",
             "EQUIRECTANGULAR": "640 480"}
    for _, name, n, model in table:
        if model is None:
            with pytest.raises(ft.error, match="has no exact counterpart"):
                ft.readColmapCamerasFromBuffer(f"1 {name} 640 480{' 0' * n}\n".encode(), "cameras.txt")
        else:
            assert len(lines[name].split()) == n
            line = f"1 {name} 640 480 {lines[name]}\n".encode()
            assert ft.readColmapCamerasFromBuffer(line, "cameras.txt")[1].model == model


@pytest.fixture(scope="module")
def models(tmp_path_factory):
    """A small synthetic model as text, and as COLMAP's binary files when pycolmap is there to write them."""
    text = tmp_path_factory.mktemp("cr_txt")
    write_text_model(make_scene(num_points=40, seed=5), str(text))
    out = {"text": text}
    try:
        import pycolmap
    except ImportError:
        return out
    binary = tmp_path_factory.mktemp("cr_bin")
    r = pycolmap.Reconstruction()
    r.read_text(str(text))
    r.write_binary(str(binary))
    for extra in ("rigs.bin", "frames.bin"):
        if (binary / extra).exists():
            (binary / extra).unlink()
    out["binary"] = binary
    return out


@pytest.mark.parametrize("fmt", ["text", "binary"])
def test_reading_a_colmap_model_writes_no_file_and_reads_its_cameras_once(fmt, models, tmp_path, monkeypatch):
    if fmt not in models:
        pytest.skip("pycolmap is not installed (it writes the binary model)")
    folder = models[fmt]
    before = sorted(os.listdir(folder))
    scratch = tmp_path / "tmp"
    scratch.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(scratch))

    def refuse(*a, **k):
        raise AssertionError("a temporary file was made")

    for name in ("mkstemp", "mkdtemp", "NamedTemporaryFile", "TemporaryFile", "TemporaryDirectory",
                 "SpooledTemporaryFile"):
        monkeypatch.setattr(tempfile, name, refuse)
    opened = []
    real_open = builtins.open

    def watched_open(file, mode="r", *a, **k):
        opened.append((str(file), mode))
        return real_open(file, mode, *a, **k)

    monkeypatch.setattr(builtins, "open", watched_open)
    m = cm.read_model(str(folder))
    cams = cm.cameras_for_images(m)
    assert not [o for o in opened if any(c in o[1] for c in "wax+")], opened
    ext = ".bin" if fmt == "binary" else ".txt"
    assert [o[0] for o in opened].count(str(folder / ("cameras" + ext))) == 1, opened  # read once, by read_model
    assert sorted(os.listdir(folder)) == before and os.listdir(scratch) == []
    lenses = ft.readColmapCameras(folder / ("cameras" + ext))
    assert m.cameras == lenses and list(m.camera_ids) == list(lenses)
    for i, c in enumerate(cams):
        lens = lenses[int(m.image_camera_ids[i])]
        assert c.model == lens.model and tuple(c.imageSize) == tuple(lens.imageSize)
        np.testing.assert_array_equal(c.params, lens.params)


def test_a_model_made_without_its_cameras_reads_them_from_its_folder(models):
    m = cm.read_model(str(models["text"]))
    bare = cm.ColmapModel(**{**m.__dict__, "cameras": {}})
    assert m.cameras and cm.cameras_for_images(bare) == cm.cameras_for_images(m)
