# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""doc/bad_inputs.md cannot drift: every row names a test that exists (and its parameter, if
any), and every test of the bad-input suites has a row."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CATALOGUE = ROOT / "doc" / "bad_inputs.md"
COVERED = ["test/test_bad_input.cpp", "test/test_hostile_files.cpp", "test/python/test_hostile_files.py"]


def rows():
    for line in CATALOGUE.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 3 and cells[0] not in ("bad input", "---"):
            spans = re.findall(r"`([^`]+)`", cells[2])
            yield cells[0], spans


def cpp_defines(text: str, ref: str) -> bool:
    m = re.fullmatch(r"(\w+)\.(\w+)(?:/(\w+))?", ref)
    if not m:
        return False
    suite, name, param = m.groups()
    macro = r"TEST_P" if param else r"TEST(?:_F)?"
    if not re.search(rf"\b{macro}\(\s*{suite}\s*,\s*{name}\s*\)", text):
        return False
    # A parameter is a reader's name in the file's table, or a line of test/fuzz/targets.def.
    return param is None or f'"{param}"' in text or re.search(rf"FISHEYETRI_FUZZ_TARGET\({param},", text) is not None


def py_defines(text: str, ref: str) -> bool:
    m = re.fullmatch(r"(\w+)(?:\[(.+)\])?", ref)
    if not m:
        return False
    name, param = m.groups()
    return re.search(rf"^def {name}\(", text, re.M) is not None and (param is None or f'"{param}"' in text)


def test_every_row_names_an_existing_test():
    table = list(rows())
    assert len(table) > 40
    for what, spans in table:
        assert len(spans) == 2, f"row {what!r}: the test column needs `file` `test`"
        path, ref = spans
        f = ROOT / path
        assert f.is_file(), f"row {what!r}: no file {path}"
        text = f.read_text()
        if (f.parent / "targets.def").is_file():
            text += (f.parent / "targets.def").read_text()
        ok = py_defines(text, ref) if path.endswith(".py") else cpp_defines(text, ref)
        assert ok, f"row {what!r}: {path} defines no test {ref}"


def test_every_bad_input_test_has_a_row():
    named = {(spans[0], re.split(r"[/\[]", spans[1])[0]) for _, spans in rows() if len(spans) == 2}
    for path in COVERED:
        text = (ROOT / path).read_text()
        if path.endswith(".py"):
            tests = re.findall(r"^def (test_\w+)\(", text, re.M)
        else:
            tests = [f"{s}.{n}" for s, n in re.findall(r"^TEST(?:_P|_F)?\(\s*(\w+)\s*,\s*(\w+)\s*\)", text, re.M)]
        missing = [t for t in tests if (path, t) not in named]
        assert missing == [], f"{path}: tests without a row in doc/bad_inputs.md: {missing}"


# ------------------------------------------------------------------ message text of the calibration-file rows
# Each row below is reproduced here and its first message in the catalogue (`<path>` for the file,
# `...` for an elided part) must match what the reader raises, word for word.

_CAM = ("  camera_model: pinhole\n  intrinsics: [458.654, 457.296, 367.215, 248.375]\n  distortion_model: radtan\n"
        "  distortion_coeffs: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n  resolution: [752, 480]\n")
_T0 = [[0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975],
       [0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768],
       [-0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949], [0, 0, 0, 1]]
_T1 = [[0.0125552670891, -0.999755099723, 0.0182237714554, -0.0198435579556],
       [0.999598781151, 0.0130119051815, 0.0251588363115, 0.0453689425024],
       [-0.0253898008918, 0.0179005838253, 0.999517347078, 0.00786212447038], [0, 0, 0, 1]]


def _rows(key, T):
    return f"  {key}:\n" + "".join(f"    - [{', '.join(repr(float(v)) for v in r)}]\n" for r in T)


def _opencv_yaml(d, extra="", k="657.5, 0., 319.5, 0., 657.5, 239.5, 0., 0., 1."):
    n = d.count(",") + 1
    return (f"%YAML:1.0\n---\n{extra}camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ {k} ]\n"
            f"distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: {n}\n   dt: d\n   data: [ {d} ]\n")


def _colmap_bin() -> bytes:
    """test/data/colmap_cameras.bin's records: COLMAP's documentation cameras and an OPENCV_FISHEYE one."""
    import struct

    recs = [(1, 2, 3072, 2304, [2559.81, 1536, 1152, -0.0204997]), (2, 1, 3072, 2304, [2560.56, 2560.56, 1536, 1152]),
            (7, 5, 1280, 800, [285.72, 286.05, 642.81, 399.13, -0.0055, 0.0412, -0.0387, 0.0067])]
    b = struct.pack("<Q", len(recs))
    for i, m, w, h, p in recs:
        b += struct.pack("<IiQQ", i, m, w, h) + struct.pack(f"<{len(p)}d", *p)
    return b


def _message_cases():
    import numpy as np

    import fisheyetri as ft

    T10 = np.linalg.inv(np.array(_T1)) @ np.array(_T0)
    return {
        "RigFiles.KalibrWithoutAnyPoseOfCam1NamesTheKeysThatWouldDo":
            (".yaml", "cam0:\n" + _CAM + "cam1:\n" + _rows("T_imu_cam", _T1) + _CAM, ft.readKalibrCamchain),
        "RigFiles.KalibrTCamImuAndTImuCamMustAgree":
            (".yaml", "cam0:\n" + _rows("T_cam_imu", _T0) + _rows("T_imu_cam", _T0) + _CAM, ft.readKalibrCamchain),
        "RigFiles.KalibrTCnCnm1AndImuTransformsMustAgree":
            (".yaml", "cam0:\n" + _rows("T_imu_cam", _T0) + _CAM + "cam1:\n" + _rows("T_cn_cnm1", np.linalg.inv(T10))
             + _rows("T_imu_cam", _T1) + _CAM, ft.readKalibrCamchain),
        "RigFiles.KalibrFlatSixteenNumberTransformIsRowMajor":
            (".yaml", "cam0:\n" + _CAM + "cam1:\n  T_cn_cnm1: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0]\n" + _CAM,
             ft.readKalibrCamchain),
        "RigFiles.KalibrImuWorldFrameWithoutAnImuTransformIsRefused":
            (".yaml", "cam0:\n" + _CAM, lambda p: ft.readKalibrCamchain(p, worldFrame="imu")),
        "RigFiles.OpencvTutorialFiveCoefficientsReadAsFullOpencvProjectingLikeCvProjectPoints":
            (".yml", _opencv_yaml("0.1, 0.01, 0, 0, 0.001"), ft.readOmnidirCalibration),
        "RigFiles.OpencvFourCoefficientsAreAmbiguousUntilTheLensIsNamed":
            (".yml", _opencv_yaml("0.1, 0.01, 0, 0").replace("distortion_coefficients", "D"), ft.readOpenCVCalibration),
        "RigFiles.OpencvFisheyeModelKeyDecidesAndContradictingLensIsRefused":
            (".yml", _opencv_yaml("0.1, 0.01, 0, 0", "fisheye_model: 1\n"),
             lambda p: ft.readOpenCVCalibration(p, "perspective")),
        "RigFiles.OpencvThinPrismAndTiltTermsAreReadWhenZeroAndRefusedByNameOtherwise":
            (".yml", _opencv_yaml("0.1, 0.01, 0, 0, 0.001, 0, 0, 0, 0, 0.002, 0, 0"), ft.readOpenCVCalibration),
        "RigFiles.OpencvOtherCoefficientCountsAndSkewAreRefused":
            (".yml", _opencv_yaml("0.1, 0.01, 0, 0, 0.001, 0.2"), ft.readOpenCVCalibration),
        "RigFiles.ColmapCamerasBinTruncatedOversizedOrUnknownModelIsRefusedSayingWhere":
            (".bin", _colmap_bin()[:-5], lambda p: ft.readColmapCameras(p)),
        "RigFiles.XmlThatIsNoCalibrationSaysSoBeforeWhy":
            (".xml", '<?xml version="1.0"?>\n<opencv_storage>\n<camera><name>left</name></camera>\n'
                     "<camera><name>right</name></camera>\n</opencv_storage>\n", ft.readOpenCVCalibration),
    }


def _catalogue_message(test_ref: str) -> str:
    """The first message quoted in the row whose test is test_ref."""
    for line in CATALOGUE.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 3 and f"`{test_ref}`" in cells[2]:
            return re.findall(r"`([^`]+)`", cells[1])[0]
    raise AssertionError(f"no catalogue row for {test_ref}")


def test_calibration_file_rows_quote_the_readers_messages(tmp_path):
    import fisheyetri as ft

    for ref, (ext, text, read) in _message_cases().items():
        path = tmp_path / (ref.split(".")[1] + ext)
        if isinstance(text, bytes):
            path.write_bytes(text)
        else:
            path.write_text(text)
        try:
            read(str(path))
        except ft.error as e:
            got = str(e)
        else:
            raise AssertionError(f"{ref}: no error")
        want = _catalogue_message(ref)
        pattern = ".*".join(re.escape(part).replace(re.escape("<path>"), ".+") for part in want.split("..."))
        assert re.fullmatch(pattern, got), f"{ref}:\n  catalogue: {want}\n  reader:    {got}"


# ------------------------------------------------------------------ message text of the triangulation rows
# Each row of "Cameras and triangulation" that quotes a message has its input here: one call per
# quoted message, in the row's order; each must raise fisheyetri.error with that message (`...`
# for an elided part; a quote that starts with the function's name is the whole message, one that
# does not is its end). A row that quotes a message and has no input here fails the test, unless it
# is in _NOT_REPRODUCED (the indices of the quotes Python cannot reach, with the reason).

_NOT_REPRODUCED = {
    # The second quote is the message of a camera field set invalid after construction, which
    # Python cannot do (Camera's K, D and xi are read-only there).
    "BadInput.NegativeXiThrows": (1,),
    "BadInput.EachDefectOfAUnifiedCameraInABatchIsNamed": (0,),
    # The depth message is the C++ one: Python converts integer pixels to float64 (the C++ test
    # BadInput.WrongShapeThrows checks that message).
    "BadInput.WrongShapeThrows": (1,),
    # The C++ message of a D of the wrong size (Python checks the shape first: the next quote).
    "BadInput.NonRotationThrows": (1,),
    "BadInput.BatchWithBadShapeThrowsButNanTracksGetStatus": (0,),
}


def _triangulation_cases():
    import numpy as np

    import fisheyetri as ft

    K = np.array([[300.0, 0, 600], [0, 200, 400], [0, 0, 1]])

    def cams():
        return [ft.Camera(K, None, 0.5, np.zeros(3), np.zeros(3)), ft.Camera(K, None, 0.5, np.zeros(3), np.array([-1.0, 0, 0]))]

    px = np.array([[610.0, 400], [580, 400]])
    centers, bearings = np.array([[0.0, 0, 0], [1, 0, 0]]), np.array([[0.1, 0, 1], [-0.1, 0, 1]])
    k_inf, k_fx0 = K.copy(), K.copy()
    k_inf[0, 2], k_fx0[0, 0] = np.inf, 0.0
    obs = ft.triangulateObservations
    return {
        "test_certificate_fields_are_checked_at_the_boundary": [lambda: ft.Certificate(centers=np.zeros((3, 2))),
                                                                lambda: ft.Certificate(taus=1.0)],
        "BadInput.FewerThanTwoViewsThrows": [lambda: ft.triangulate(cams()[:1], px[:1])],
        "BadInput.MismatchedCountsThrow": [lambda: ft.triangulate(cams(), np.vstack([px, px[1:]]))],
        "BadInput.WrongShapeThrows": [lambda: ft.triangulate(cams(), np.ones((2, 3)))],
        "BadInput.NanPixelThrows": [lambda: ft.triangulate(cams(), np.array([[610.0, 400], [np.nan, 400]]))],
        "BadInput.NegativeXiThrows": [lambda: ft.Camera(K, None, -0.2)],
        "BadInput.NonFiniteXiOrKThrows": [lambda: ft.Camera(k_inf, None, 0.5), lambda: ft.Camera(k_fx0, None, 0.5)],
        "BadInput.NonRotationThrows": [lambda: ft.Camera(K, None, 0.5, 2.0 * np.eye(3), np.zeros(3)),
                                       lambda: ft.Camera(K, np.zeros(3), 0.5)],
        "BadInput.UnknownMethodOrBadParamsThrow": [lambda: ft.triangulate(cams(), px, method=42),
                                                   lambda: ft.triangulate(cams(), px, maxDistanceRel=-1.0)],
        "SdpMethod.BadSdpParamsThrow": [lambda: ft.triangulate(cams(), px, method=ft.METHOD_SDP, sdpMaxIterations=0),
                                        lambda: ft.triangulate(cams(), px, method=ft.METHOD_SDP, certRelTol=-1.0)],
        "Uncertainty.SettingsAreChecked": [
            lambda: ft.triangulateRays(np.array([[0.0, 0, 0], [1, 0, 0]]), np.array([[0.0, 0, 1], [0, 0, 1]]),
                                       pixelSigma=0.0)],
        "BadInput.BatchWithBadShapeThrowsButNanTracksGetStatus": [lambda: ft.triangulatePoints(cams(), np.zeros((3, 5)))],
        "BadInput.ObservationIndexOutOfRangeThrowsNamingTheRow": [lambda: obs(cams(), [0, -3], [0, 1], px),
                                                                  lambda: obs(cams(), [0, 0], [0, 2], px)],
        "BadInput.ObservationDuplicatePointCameraPairThrows": [
            lambda: obs(cams(), [4, 2, 4], [1, 0, 1], np.vstack([px, px[1:]]))],
        "BadInput.ObservationCountOrShapeMismatchThrows": [lambda: obs(cams(), [0, 0], [0], px),
                                                           lambda: obs(cams(), [0, 0, 0], [0, 1, 1], px)],
        "test_triangulate_tracks_refuses_an_unknown_rule_and_priors_of_the_wrong_shape": [
            lambda: ft.triangulateTracks(cams(), [0, 0], [0, 1], px, repeatedImages="last"),
            lambda: ft.triangulateTracks(cams(), [0, 0], [0, 1], px, priorPoints=np.zeros(4))],
        "Consensus.BadOutlierSettingsThrow": [lambda: ft.triangulateRays(centers, bearings, maxAngularError=np.nan)],
        "Consensus.UnknownInlierRuleThrows": [lambda: ft.triangulateRays(centers, bearings, inlierRule=3)],
        "BadInput.BadSyntheticSettingsThrow": [lambda: ft.makeSyntheticInstance(numCameras=1)],
        "BadInput.SyntheticFieldOfViewBeyondTheModelThrows": [lambda: ft.makeSyntheticInstance(xi=0.0, maxRayAngleDeg=150.0)],
        "test_model_camera_misuse_raises_error_naming_the_argument": [
            lambda: ft.modelFromString("STEREO"),
            lambda: ft.Camera(model="DOUBLE_SPHERE", params=[1.0, 2.0, 3.0]),
            lambda: ft.Camera(K, None, 0.5, model="UCM", params=[300.0, 300, 600, 400, 0.5])],
    }


def _section_rows(title):
    """(test ref, quoted spans of the message column) of every row of the section `title`."""
    text = CATALOGUE.read_text()
    body = text[text.index(f"## {title}\n"):]
    body = body[: body.find("\n## ", 4)] if "\n## " in body[4:] else body
    for line in body.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 3 and cells[0] not in ("bad input", "---"):
            yield re.findall(r"`([^`]+)`", cells[2])[1], re.findall(r"`([^`]+)`", cells[1])


def _is_message(span):
    """A quoted exception message, not a name (STATUS_DEGENERATE, fisheyetri.error): words."""
    return " " in span


PLACEHOLDERS = ("<path>", "<dir>", "<reader>", "<line>")


def _matches(want, got):
    """Whether `got` is the quoted message `want` (`...` an elided part, <path> / <dir> a file or
    folder): the whole of it when the quote starts with a name and a colon, else its end."""
    def part_pattern(part):
        text = re.escape(part)
        for p in PLACEHOLDERS:
            text = text.replace(re.escape(p), ".+")
        return text

    pattern = ".*".join(part_pattern(part) for part in want.split("..."))
    if re.match(r"\w+: ", want):
        return re.fullmatch(pattern, got, re.S) is not None
    return re.search(pattern + r"\Z", got, re.S) is not None


def test_triangulation_rows_quote_the_messages_the_code_prints():
    import fisheyetri as ft

    cases = _triangulation_cases()
    checked = 0
    for ref, spans in _section_rows("Cameras and triangulation (C++ and Python)"):
        quotes = [s for s in spans if _is_message(s)]
        if not quotes:
            continue
        calls = cases.get(ref, [])
        skipped = _NOT_REPRODUCED.get(ref, ())
        expected = len(quotes) - len(skipped)
        assert len(calls) == expected, f"{ref}: {len(quotes)} quoted messages, {len(calls)} inputs here"
        for i, want in enumerate(q for j, q in enumerate(quotes) if j not in skipped):
            try:
                calls[i]()
            except ft.error as e:
                got = str(e)
            else:
                raise AssertionError(f"{ref}: no error for {want!r}")
            assert _matches(want, got), f"{ref}:\n  catalogue: {want}\n  code:      {got}"
            checked += 1
    assert checked >= 25


def assert_row_quotes(test_ref, got):
    """For a row's own test: `got` (what the code printed) is one of the messages quoted in the row
    whose test is `test_ref` (its test column's second span)."""
    for line in CATALOGUE.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 3 and cells[0] not in ("bad input", "---"):
            spans = re.findall(r"`([^`]+)`", cells[2])
            if len(spans) == 2 and spans[1] == test_ref:
                quotes = [q for q in re.findall(r"`([^`]+)`", cells[1]) if _is_message(q)]
                assert quotes, f"{test_ref}: the row quotes no message"
                assert any(_matches(q, got) for q in quotes), f"{test_ref}:\n  catalogue: {quotes}\n  code:      {got}"
                return
    raise AssertionError(f"no catalogue row names {test_ref}")
