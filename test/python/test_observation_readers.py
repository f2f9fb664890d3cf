# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""The observations CSV readers (fisheyetri.observation_readers): the numpy reader, which every
install has, gives the arrays of the row-by-row scan and of the pyarrow reader across chunk
boundaries and label kinds; what it refuses reaches the scan's line-numbered message; the CLI run
without pyarrow (as after a plain ``pip install .``) reads with it and writes the same points."""

import os
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

import fisheyetri as ft
from fisheyetri import io as ftio
from fisheyetri import observation_readers as readers

FIELDS = ("point_id", "camera_id", "uv", "point2d_index")


def have_pyarrow():
    try:
        import pyarrow.csv  # noqa: F401
    except ImportError:
        return False
    return True


def label_zoo(n, rng):
    """n labels of every kind the key spaces tell apart: canonical integers (dense, then beyond the
    dense table), integers with a leading zero or a sign, padded integers (the same label as the
    bare one), text, text longer than the reader's first label width, non-ASCII text."""
    kinds = [
        lambda i: str(i % 40),
        lambda i: str(10**15 + i % 7),
        lambda i: "0" + str(i % 40),
        lambda i: "+" + str(i % 5),
        lambda i: "  " + str(i % 40) + " ",
        lambda i: f"pt{i % 30}",
        lambda i: "track-" + "x" * 40 + str(i % 3),
        lambda i: "Zürich-" + "é" * (i % 4),
        lambda i: "0",
    ]
    return [kinds[k](int(j)) for k, j in zip(rng.integers(0, len(kinds), n), rng.integers(0, 1000, n))]


def write_rows(path, labels, cams, uv, order=("point_id", "camera_id", "u", "v")):
    cols = {"point_id": labels, "camera_id": [str(c) for c in cams], "u": [f"{x:.6f}" for x in uv[:, 0]],
            "v": [repr(float(x)) for x in uv[:, 1]], "extra": ["e"] * len(labels)}
    with open(path, "w", encoding="utf-8", newline="") as f:
        f.write(",".join(order) + "\n")
        for r in range(len(labels)):
            f.write(",".join(cols[c][r] for c in order) + ("\r\n" if r % 7 == 0 else "\n"))
            if r % 50 == 0:
                f.write("\n")  # blank lines are skipped


def zoo_file(tmp_path, n=3000, V=6, seed=3):
    rng = np.random.default_rng(seed)
    labels = label_zoo(4 * n, rng)
    cams = rng.integers(0, V, 4 * n)
    seen, keep = set(), []
    for r, (lab, c) in enumerate(zip(labels, cams)):
        key = (lab.strip(), int(c))
        if key not in seen:
            seen.add(key)
            keep.append(r)
    keep = keep[:n]
    labels = [labels[r] for r in keep]
    cams = cams[keep]
    uv = rng.uniform(-50, 1300, size=(len(keep), 2))
    path = tmp_path / "obs.csv"
    write_rows(path, labels, cams, uv, order=("v", "extra", "point_id", "u", "camera_id"))
    return path, V


def arrays(obs):
    return {"point_id": obs.point_ids, "camera_id": obs.camera_index, "uv": obs.uv, "point2d_index": obs.point2d_index,
            "point_index": obs.point_index, "per_camera": obs.per_camera}


def assert_same(a, b, what):
    for k in a:
        if isinstance(a[k], list):
            assert a[k] == b[k], (what, k)
        else:
            assert a[k].dtype == b[k].dtype and np.array_equal(a[k], b[k]), (what, k)


@pytest.mark.parametrize("chunk", [64, 1000, 1 << 22])
def test_the_numpy_reader_gives_the_scans_arrays_across_chunks_and_label_kinds(tmp_path, monkeypatch, chunk):
    path, V = zoo_file(tmp_path)
    monkeypatch.setattr(readers, "CHUNK_BYTES", chunk)
    header, col = ftio._read_header(str(path))
    # The numpy reader takes this file itself (no fallback to the scan, which would make the
    # comparison below trivial).
    labels, index, cams, uv, p2d, per_camera = readers.read_numpy(str(path), col, V).finish()
    ref = arrays(ftio.read_observation_list(str(path), V, engine="python"))
    got = arrays(ftio.ObservationList(labels, index, cams, uv, p2d, per_camera))
    assert_same(ref, got, "numpy")
    assert_same(ref, arrays(ftio.read_observation_list(str(path), V, engine="numpy")), "numpy engine")
    # The labels are text: "7", "07", "+7" and " 7 " are three labels (" 7 " is "7"), in order of
    # first appearance.
    assert len(set(ref["point_id"])) == len(ref["point_id"])
    assert all(p == p.strip() for p in ref["point_id"])
    assert {"0", "00"} <= set(ref["point_id"]) and any(p.startswith("+") for p in ref["point_id"])
    first = {}
    for i in ref["point_index"].tolist():
        first.setdefault(i, len(first))
    assert list(first) == sorted(first)


def test_the_numpy_reader_gives_the_pyarrow_readers_arrays(tmp_path, monkeypatch):
    if not have_pyarrow():
        pytest.skip("pyarrow not installed: the numpy reader is compared with the scan above")
    path, V = zoo_file(tmp_path, seed=5)
    monkeypatch.setattr(readers, "CHUNK_BYTES", 4096)
    header, col = ftio._read_header(str(path))
    from_numpy = arrays(ftio.ObservationList(*readers.read_numpy(str(path), col, V).finish()))
    from_pyarrow = arrays(ftio.ObservationList(*readers.read_pyarrow(str(path), header, col, V).finish()))
    assert_same(from_pyarrow, from_numpy, "numpy against pyarrow")


def test_canonical_integers_are_the_labels_that_are_their_own_decimal_text():
    labels = np.array(["0", "7", "17", "007", "+7", "-1", "1e3", "7.0", " 7", "", "x7", "9" * 18, "9" * 19, "١٢"])
    mask, values = readers.canonical_integers(labels)
    assert mask.tolist() == [True, True, True] + [False] * 8 + [True, False, False]
    assert values[mask].tolist() == [0, 7, 17, 10**18 - 1]


def test_the_label_index_keeps_first_appearance_order_when_the_dense_table_gives_way():
    index = readers.LabelIndex(dense_limit=100)
    a = index.add(*chunk_of(["5", "x", "5", "3"]))
    b = index.add(*chunk_of(["10000000", "3", "y", "x", "12"]))  # beyond the table: sorted keys from here
    c = index.add(*chunk_of(["12", "5", "z"]))
    assert a.tolist() == [0, 1, 0, 2] and b.tolist() == [3, 2, 4, 1, 5] and c.tolist() == [5, 0, 6]
    assert index.labels() == ["5", "x", "3", "10000000", "y", "12", "z"]


def chunk_of(labels):
    is_int, ints = readers.canonical_integers(np.array(labels))
    return is_int, ints, np.array([s for s, k in zip(labels, is_int) if not k])


BAD = {
    "quoted label": ('"p 1",0,1,2\n', None),  # not bad: quotes are the scan's (and pyarrow's) to read
    "short row": ("1,0,1\n", "expected 4 fields"),
    "non-numeric pixel": ("1,0,x,2\n", "not numeric"),
    "camera outside the rig": ("1,5,1,2\n", "unknown camera id 5"),
    "non-finite pixel": ("1,0,inf,2\n", "not finite"),
    "empty label": ("  ,0,1,2\n", "empty point_id"),
    "pair twice": ("1,1,1,2\n", "observed twice"),
    "NUL byte": ("1,0,1,2\x00\n", "not numeric"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_what_the_numpy_reader_refuses_gets_the_scans_line_numbered_message(tmp_path, case):
    row, needle = BAD[case]
    path = tmp_path / "obs.csv"
    path.write_text("point_id,camera_id,u,v\n0,0,1,2\n1,1,3,4\n" + row + "2,0,5,6\n", encoding="utf-8")
    header, col = ftio._read_header(str(path))
    with pytest.raises(readers.NotTheSimpleCase):
        readers.read_numpy(str(path), col, 2).finish()
    if needle is None:
        obs = ftio.read_observation_list(str(path), 2, engine="numpy")
        assert obs.point_ids == ["0", "1", "p 1", "2"]
        return
    with pytest.raises(ftio.InputError) as e:
        ftio.read_observation_list(str(path), 2, engine="numpy")
    assert str(e.value).startswith(f"{path}:4: ") and needle in str(e.value)


def test_an_unknown_reader_engine_is_refused(tmp_path):
    path = tmp_path / "obs.csv"
    path.write_text("point_id,camera_id,u,v\n0,0,1,2\n")
    with pytest.raises(ValueError, match="engine must be 'auto', 'pyarrow', 'numpy' or 'python', not 'pyarow'"):
        ftio.read_observation_list(str(path), 2, engine="pyarow")


# Rows of the cells real files hold, with the hostile ones mixed in.
CELL = st.one_of(
    st.integers(-3, 12).map(str),
    st.sampled_from(["0", "007", "+3", " 4 ", "1.5", "-0.25", "1e3", "nan", "inf", "", " ", '"q"', '"a,b"', "é", "x" * 40,
                     "1_000", "0x10", "\x00"]),
    st.floats(allow_nan=False, allow_infinity=False, width=32).map(repr),
    st.text(alphabet="abz09 .-", max_size=6),
)
LABEL = st.one_of(st.integers(0, 30).map(str), st.sampled_from(["007", "+3", " 4 ", "p", "é", "x" * 40, "10" * 9, "9" * 19]))
GOOD_ROW = st.tuples(LABEL, st.integers(0, 3).map(str), st.floats(-1e4, 1e4).map(repr),
                     st.floats(-1e4, 1e4).map(lambda x: f"{x:.6f}")).map(",".join)
# Files of good rows only (read unless a pair repeats), and files with hostile rows among them.
ROWS = st.one_of(st.lists(GOOD_ROW, max_size=25, unique_by=lambda r: (r.split(",")[0].strip(), r.split(",")[1])),
                 st.lists(st.one_of(GOOD_ROW, GOOD_ROW, st.lists(CELL, min_size=3, max_size=5).map(",".join)), max_size=25))


def outcome(path, cameras, engine):
    try:
        return arrays(ftio.read_observation_list(str(path), cameras, engine=engine))
    except ftio.InputError as e:
        return str(e)


@settings(max_examples=int(os.environ.get("FISHEYETRI_HYPOTHESIS_EXAMPLES", "300")), deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(rows=ROWS, ending=st.sampled_from(["\n", "\r\n"]), cameras=st.sampled_from([1, 4, 4]))
def test_every_reader_gives_the_scans_arrays_or_its_message_on_generated_files(tmp_path, rows, ending, cameras):
    path = tmp_path / "obs.csv"
    path.write_text(ending.join(["point_id,camera_id,u,v", *rows]) + ending, encoding="utf-8")
    ref = outcome(path, cameras, "python")
    event("read" if not isinstance(ref, str) else "refused")
    for engine in ["numpy"] + (["pyarrow"] if have_pyarrow() else []):
        got = outcome(path, cameras, engine)
        if isinstance(ref, str):
            assert got == ref, engine
        else:
            assert not isinstance(got, str), (engine, got)
            assert_same(ref, got, engine)


def cli_rig(tmp_path):
    inst = ft.makeSyntheticInstance(numCameras=4, seed=11, imageNoise=0.5)
    rig = tmp_path / "rig.yml"
    ft.writeOmnidirCalibration(str(rig), inst.cameras)
    rng = np.random.default_rng(2)
    X = np.asarray(inst.point) + rng.uniform(-1, 1, size=(300, 3))
    rows = ["point_id,camera_id,u,v"]
    for v, cam in enumerate(inst.cameras):
        uv = ft.projectPoints(X, cam).reshape(-1, 2) + rng.uniform(-0.5, 0.5, size=(len(X), 2))
        rows += [f"{p if p % 3 else f'p{p}'},{v},{u:.6f},{w:.6f}" for p, (u, w) in enumerate(uv)]
    obs = tmp_path / "obs.csv"
    obs.write_text("\n".join(rows) + "\n")
    return rig, obs


# The CLI as after a plain `pip install .`: pyarrow unimportable; the row-by-row scan and the
# vectorized pyarrow reader made to fail, so that only the numpy reader can have read the file.
CHILD_WITHOUT_PYARROW = """
import sys
sys.modules["pyarrow"] = None
from fisheyetri import io, observation_readers
def refuse(*args, **kwargs):
    raise AssertionError("not the numpy reader")
io._scan_observations = refuse
observation_readers.read_pyarrow = refuse
from fisheyetri.cli import main
sys.exit(main(sys.argv[1:]))
"""


def test_the_cli_without_pyarrow_reads_with_numpy_and_writes_the_points_of_the_default_reader(tmp_path):
    rig, obs = cli_rig(tmp_path)
    args = ["triangulate", "--cameras", str(rig), "--observations", str(obs), "--threads", "2", "--no-progress", "-q"]
    plain = subprocess.run([sys.executable, "-c", CHILD_WITHOUT_PYARROW] + args +
                           ["--out", str(tmp_path / "plain.ply"), "--csv", str(tmp_path / "plain.csv")],
                           capture_output=True, text=True, timeout=300)
    assert plain.returncode == 0, plain.stderr
    from fisheyetri import cli

    assert cli.main(args + ["--out", str(tmp_path / "default.ply"), "--csv", str(tmp_path / "default.csv")]) == 0
    a, b = ftio.read_ply(str(tmp_path / "plain.ply")), ftio.read_ply(str(tmp_path / "default.ply"))
    assert len(a["x"]) == 300 and set(a) == set(b)
    for k in a:
        assert np.array_equal(a[k], b[k], equal_nan=True), k
    assert (tmp_path / "plain.csv").read_text() == (tmp_path / "default.csv").read_text()
    # The numpy reader read the scan's arrays, and so did the default one (pyarrow when installed).
    from_numpy = arrays(ftio.read_observation_list(str(obs), 4, engine="numpy"))
    assert_same(arrays(ftio.read_observation_list(str(obs), 4, engine="python")), from_numpy, "scan against numpy")
    assert_same(arrays(ftio.read_observation_list(str(obs), 4)), from_numpy, "default against numpy")
